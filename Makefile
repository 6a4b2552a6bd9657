# levitator — build, test, demo.  On a fresh Debian 12 machine:
#     make demo    # installs the packages (apt-get, as root), builds, runs scenes/default.yaml
#     make test    # builds and runs every test
.SUFFIXES:

CC      ?= cc
PREFIX  ?= /usr/local
BUILD   ?= build
OPT     ?= -O2 -g
SAN     ?=
PKGS     = ode osmesa libavcodec libavformat libswscale libavutil libpng gsl yaml-0.1 plplot freetype2
TESTPKGS = cmocka

# Debian packages behind PKGS (and the tests, fonts and tools the project uses).
APT_PKGS = build-essential pkg-config libode-dev libosmesa6-dev libgl1-mesa-dri \
           libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libpng-dev \
           libgsl-dev libyaml-dev libplplot-dev plplot-driver-cairo libfreetype-dev \
           fonts-dejavu-core libcmocka-dev

WARN    = -std=c11 -Wall -Wextra -Wpedantic -Wmissing-prototypes -Wstrict-prototypes \
          -Wvla -Werror
DEFS    = -D_DEFAULT_SOURCE -DLEV_SHADER_DIR='"$(abspath shaders)"' \
          -DLEV_DATA_DIR='"$(abspath data)"'
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CFLAGS_ALL = $(WARN) $(OPT) $(SAN) -ffp-contract=off -fno-fast-math -Iinclude -Isrc \
             $(DEFS) $(PKG_CFLAGS) $(CFLAGS)
LDLIBS_ALL = $(PKG_LIBS) -lpthread -lm $(LDLIBS)

LIB_SRC  = $(filter-out src/main.c,$(wildcard src/*.c))
SHADERS  = $(wildcard shaders/*.vert shaders/*.frag)
GEN_OBJ  = $(BUILD)/obj/gen/shaders.o
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o) $(GEN_OBJ)
TEST_SRC = $(wildcard tests/test_*.c)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
HDRS     = $(wildcard include/levitator/*.h src/*.h tests/*.h)
DEPS_STAMP = $(BUILD)/.deps-ok

all: $(BUILD)/levitator

# ---- dependencies -----------------------------------------------------------
deps: $(DEPS_STAMP)
$(DEPS_STAMP):
	@sh tools/deps.sh $(APT_PKGS)
	@mkdir -p $(BUILD) && touch $@

# ---- build ------------------------------------------------------------------
$(BUILD)/obj/%.o: src/%.c $(HDRS) | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

# GLSL sources embedded into the library (the binary needs no shaders/ at run time).
$(BUILD)/gen/shaders.c: $(SHADERS) shaders/embed.sh
	@mkdir -p $(dir $@)
	sh shaders/embed.sh $@ $(SHADERS)

$(GEN_OBJ): $(BUILD)/gen/shaders.c src/render_shaders.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(BUILD)/liblevitator.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $(LIB_OBJ)

$(BUILD)/levitator: $(BUILD)/obj/main.o $(BUILD)/liblevitator.a
	$(CC) $(OPT) $(SAN) -o $@ $(BUILD)/obj/main.o $(BUILD)/liblevitator.a $(LDLIBS_ALL)

$(BUILD)/tests/%: tests/%.c $(BUILD)/liblevitator.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Itests -o $@ $< $(BUILD)/liblevitator.a $(LDLIBS_ALL) \
	    $(shell pkg-config --libs $(TESTPKGS) 2>/dev/null)

# ---- use --------------------------------------------------------------------
demo: $(BUILD)/levitator
	@mkdir -p renders
	$(BUILD)/levitator run scenes/default.yaml --csv renders/default.csv
	@echo "demo: wrote renders/default.csv"

test: $(BUILD)/levitator $(TEST_BIN)
	@sh tests/run.sh $(BUILD)

bench: $(BUILD)/levitator
	@sh bench/run.sh $(BUILD)

# Regenerate the golden images of tests/test_render_golden.c (check them with
# the image viewer before committing; note the Mesa version in tests/golden/README.md).
golden: $(BUILD)/tests/test_render_golden
	$(BUILD)/tests/test_render_golden --write tests/golden

# Renderer benchmark: frames/s at 640x480 4x MSAA, 10 s 30 fps video wall time.
$(BUILD)/bench_render: bench/render.c $(BUILD)/liblevitator.a $(HDRS)
	$(CC) $(CFLAGS_ALL) -o $@ $< $(BUILD)/liblevitator.a $(LDLIBS_ALL)

bench-render: $(BUILD)/bench_render
	$(BUILD)/bench_render

clean:
	rm -rf $(BUILD)

.PHONY: all deps demo test bench bench-render golden clean
