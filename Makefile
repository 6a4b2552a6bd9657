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
	$(BUILD)/levitator run scenes/default.yaml --csv renders/default.csv \
	    --events renders/default-events.csv --video renders/default.mp4 \
	    --snapshot 1.5=renders/default.png
	@echo "demo: wrote renders/default.csv, default-events.csv, default.mp4, default.png"

test: $(BUILD)/levitator $(TEST_BIN)
	@sh tests/run.sh $(BUILD)

# Figures of the paper, regenerated from the equations (issue 4).
FIG = renders/figures
# The paper's linear model (eq. 28) needs 0.0346 omega > 24.34, omega > 703 rad/s,
# v > 4.62 V to lift the sphere: at these pulses (3.0-3.55 V) it stays on the grille.
FIG_LABELS = nonlinear (3D),linear (Jacobian),paper eq. 28 (lifts > 4.62 V)
figures: $(BUILD)/levitator
	@mkdir -p $(FIG) $(BUILD)/figures
	$(BUILD)/levitator identify --intercept --plot $(FIG)/fig04_06_motor_fits.png \
	    --spinup $(FIG)/fig05_motor_spinup.png >/dev/null
	$(BUILD)/levitator analyze scenes/paper_pulse.yaml --bode $(FIG)/fig12_bode.png \
	    --rlocus $(FIG)/fig11_rlocus_correct.png >/dev/null
	$(BUILD)/levitator analyze scenes/paper_pulse.yaml --paper \
	    --rlocus $(FIG)/fig11_rlocus_paper.png >/dev/null
	@for s in paper_pulse paper_pulse_train; do \
	    for m in nonlinear linear paper-linear; do \
	        $(BUILD)/levitator run scenes/$$s.yaml --model $$m --quiet --set output.csv_period=0.01 \
	            --csv $(BUILD)/figures/$$s-$$m.csv || exit 1; \
	    done; \
	done
	$(BUILD)/levitator plot $(BUILD)/figures/paper_pulse-nonlinear.csv \
	    $(BUILD)/figures/paper_pulse-linear.csv $(BUILD)/figures/paper_pulse-paper-linear.csv \
	    --labels "$(FIG_LABELS)" \
	    --title "Single pulse: nonlinear vs linear models (cf. paper Fig. 9)" \
	    --out $(FIG)/fig09_pulse.png
	$(BUILD)/levitator plot $(BUILD)/figures/paper_pulse_train-nonlinear.csv \
	    $(BUILD)/figures/paper_pulse_train-linear.csv \
	    $(BUILD)/figures/paper_pulse_train-paper-linear.csv \
	    --labels "$(FIG_LABELS)" \
	    --title "Pulse train: nonlinear vs linear models (cf. paper Fig. 10)" \
	    --out $(FIG)/fig10_pulse_train.png
	@echo "figures: wrote $(FIG)/*.png"

$(BUILD)/bench_%: bench/bench_%.c $(BUILD)/liblevitator.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -o $@ $< $(BUILD)/liblevitator.a $(LDLIBS_ALL)

BENCH_BIN = $(patsubst bench/%.c,$(BUILD)/%,$(wildcard bench/bench_*.c))
bench: $(BUILD)/levitator $(BENCH_BIN)
	@sh bench/run.sh $(BUILD)

# Regenerate the golden images of tests/test_render_golden.c and the scene
# snapshots of tests/golden/scenes.sh (check them with
# the image viewer before committing; note the Mesa version in tests/golden/README.md).
golden: $(BUILD)/levitator $(BUILD)/tests/test_render_golden
	$(BUILD)/tests/test_render_golden --write tests/golden
	sh tests/golden/scenes.sh $(BUILD)/levitator tests/golden

# Renderer benchmark alone: frames/s at 640x480 4x MSAA, 10 s 30 fps video wall time.
bench-render: $(BUILD)/levitator $(BUILD)/bench_render
	$(BUILD)/bench_render $(BUILD)/levitator

clean:
	rm -rf $(BUILD)

.PHONY: all deps demo test bench bench-render golden clean figures
