# levitator — build, test, demo.  On a fresh Debian 12 machine:
#     make demo    # installs the packages (apt-get, as root), builds, runs scenes/default.yaml
#     make test    # builds and runs every test
.SUFFIXES:

CC      ?= cc
PREFIX  ?= /usr/local
BUILD   ?= build
OPT     ?= -O2 -g
SAN     ?=
PKGS     = ode osmesa egl libavcodec libavformat libswscale libavutil libpng gsl yaml-0.1 plplot freetype2 json-c
TESTPKGS = cmocka

# Debian packages behind PKGS (and the tests, fonts and tools the project uses).
APT_PKGS = build-essential pkg-config libode-dev libosmesa6-dev libgl1-mesa-dri \
           libegl-dev libegl-mesa0 \
           libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libpng-dev \
           libgsl-dev libyaml-dev libplplot-dev plplot-driver-cairo libfreetype-dev \
           fonts-dejavu-core libcmocka-dev time python3 \
           slurmctld slurmd slurm-client munge parallel \
           libjson-c-dev chromium python3-websocket

WARN    = -std=c11 -Wall -Wextra -Wpedantic -Wmissing-prototypes -Wstrict-prototypes \
          -Wvla -Werror
DEFS    = -D_DEFAULT_SOURCE -DLEV_SHADER_DIR='"$(abspath shaders)"' \
          -DLEV_DATA_DIR='"$(abspath data)"'
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CFLAGS_ALL = $(WARN) $(OPT) $(SAN) -ffp-contract=off -fno-fast-math -Iinclude -Isrc \
             $(DEFS) $(PKG_CFLAGS) $(CFLAGS)
LDLIBS_ALL = $(PKG_LIBS) -lpthread -lm $(LDLIBS)

# Sources live in one folder per layer (src/LAYER/LAYER_*.c, src/render/gl/); the
# program's entry point is src/cli/main.c.
SRC_ALL  = $(wildcard src/*/*.c src/*/*/*.c)
LIB_SRC  = $(filter-out src/cli/main.c,$(SRC_ALL))
SHADERS  = $(wildcard shaders/*.vert shaders/*.frag)
GEN_OBJ  = $(BUILD)/obj/gen/shaders.o $(BUILD)/obj/gen/report_assets.o
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o) $(GEN_OBJ)
TEST_SRC = $(wildcard tests/*/test_*.c)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
HDRS     = $(wildcard include/levitator/*.h src/*/*.h src/*/*/*.h tests/*.h tests/fuzz/*.h)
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

$(BUILD)/obj/gen/shaders.o: $(BUILD)/gen/shaders.c src/render/render_shaders.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

# The HTML report's CSS and JS, embedded the same way (src/report/embed.sh).
$(BUILD)/gen/report_assets.c: src/report/report.css src/report/report.js src/report/embed.sh
	@mkdir -p $(dir $@)
	sh src/report/embed.sh $@ src/report/report.css src/report/report.js

$(BUILD)/obj/gen/report_assets.o: $(BUILD)/gen/report_assets.c src/report/report_int.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(BUILD)/liblevitator.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $(LIB_OBJ)

$(BUILD)/levitator: $(BUILD)/obj/cli/main.o $(BUILD)/liblevitator.a
	$(CC) $(OPT) $(SAN) -o $@ $(BUILD)/obj/cli/main.o $(BUILD)/liblevitator.a $(LDLIBS_ALL)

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

# Figures of the paper, regenerated from the equations (docs/design.md, "Analysis").
FIG = renders/figures
# The paper's model (eq. 28) as printed needs 0.0346 omega > 24.34, omega > 703 rad/s,
# v > 4.62 V to lift the sphere: at these pulses (3.0-3.55 V) it stays on the grille.
# In deviations from the hover point (--model paper-deviation) it lifts, as in the
# paper's Figs. 9-10.
FIG_LABELS = nonlinear (3D),linear (Jacobian),paper model (eq. 28) as printed: lifts above 4.62 V,paper model (eq. 28) in deviations from hover
FIG_MODELS = nonlinear linear paper-linear paper-deviation
figures: $(BUILD)/levitator
	@mkdir -p $(FIG) $(BUILD)/figures
	$(BUILD)/levitator identify --intercept --plot $(FIG)/fig04_06_motor_fits.png \
	    --spinup $(FIG)/fig05_motor_spinup.png >/dev/null
	$(BUILD)/levitator analyze scenes/paper_pulse.yaml --bode $(FIG)/fig12_bode.png \
	    --rlocus $(FIG)/fig11_rlocus_correct.png >/dev/null
	$(BUILD)/levitator analyze scenes/paper_pulse.yaml --paper \
	    --rlocus $(FIG)/fig11_rlocus_paper.png >/dev/null
	@for s in paper_pulse paper_pulse_train; do \
	    for m in $(FIG_MODELS); do \
	        $(BUILD)/levitator run scenes/$$s.yaml --model $$m --quiet --set output.csv_period=0.01 \
	            --csv $(BUILD)/figures/$$s-$$m.csv || exit 1; \
	    done; \
	done
	$(BUILD)/levitator plot $(foreach m,$(FIG_MODELS),$(BUILD)/figures/paper_pulse-$(m).csv) \
	    --labels "$(FIG_LABELS)" \
	    --title "Single pulse, four models (cf. paper Fig. 9)" \
	    --out $(FIG)/fig09_pulse.png
	$(BUILD)/levitator plot $(foreach m,$(FIG_MODELS),$(BUILD)/figures/paper_pulse_train-$(m).csv) \
	    --labels "$(FIG_LABELS)" \
	    --title "Pulse train, four models (cf. paper Fig. 10)" \
	    --out $(FIG)/fig10_pulse_train.png
	@echo "figures: wrote $(FIG)/*.png"

$(BUILD)/bench_%: bench/bench_%.c $(BUILD)/liblevitator.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -o $@ $< $(BUILD)/liblevitator.a $(LDLIBS_ALL)

BENCH_BIN = $(patsubst bench/%.c,$(BUILD)/%,$(wildcard bench/bench_*.c))
bench: $(BUILD)/levitator $(BENCH_BIN)
	@sh bench/run.sh $(BUILD)

# Regenerate the golden images of tests/render/test_render_golden.c and the scene
# snapshots of tests/golden/scenes.sh (check them with
# the image viewer before committing; note the Mesa version in tests/golden/README.md).
golden: $(BUILD)/levitator $(BUILD)/tests/render/test_render_golden
	$(BUILD)/tests/render/test_render_golden --write tests/golden
	sh tests/golden/scenes.sh $(BUILD)/levitator tests/golden

# Renderer benchmark alone: frames/s at 640x480 4x MSAA, 10 s 30 fps video wall time.
bench-render: $(BUILD)/levitator $(BUILD)/bench_render
	$(BUILD)/bench_render $(BUILD)/levitator

# ---- hardening: sanitizer build ---------------------------------------------
# make asan: everything rebuilt into build-asan/ with ASan + UBSan, then the
# whole suite run there. Any sanitizer report fails the run: every runtime
# exits with status 86 (which no test expects, so the test that ran it fails);
# ASan/LSan also write their reports under build-asan/san-logs/ and the target
# fails if any is there (UBSan prints its report on the test's stderr).
ASAN_BUILD = build-asan
ASAN_SAN   = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
ASAN_LOGS  = $(abspath $(ASAN_BUILD))/san-logs
ASAN_ENV   = ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0:exitcode=86:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:log_path=$(ASAN_LOGS)/asan \
             UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86:log_path=$(ASAN_LOGS)/ubsan \
             LSAN_OPTIONS=suppressions=$(abspath tests/lsan.supp):print_suppressions=0:exitcode=86

asan:
	@rm -rf $(ASAN_LOGS) && mkdir -p $(ASAN_LOGS)
	$(MAKE) BUILD=$(ASAN_BUILD) OPT='-O1 -g' SAN='$(ASAN_SAN)' all $(TEST_SRC:tests/%.c=$(ASAN_BUILD)/tests/%)
	@$(ASAN_ENV) sh tests/run.sh $(ASAN_BUILD); rc=$$?; \
	if ls $(ASAN_LOGS) | grep -q .; then \
	    echo "asan: sanitizer reports:"; cat $(ASAN_LOGS)/*; rc=1; \
	else echo "asan: no sanitizer reports"; fi; exit $$rc

.PHONY: asan

# ---- hardening: fuzzing -----------------------------------------------------
# make fuzz [FUZZ_SECONDS=60]: the library rebuilt with clang into build-fuzz/
# (ASan + UBSan + libFuzzer coverage), build-fuzz/fuzz_scene linked from
# tests/fuzz/fuzz_scene.c, then run for FUZZ_SECONDS. The corpus grows in
# build-fuzz/corpus, seeded with scenes/, tests/bad_scenes/ and
# tests/fuzz/regress/; a crashing input lands in build-fuzz/crash-* (copy it to
# tests/fuzz/regress/ once fixed: tests/scene/test_fuzz_regress.c loads each).
FUZZ_BUILD   = build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_CC      = clang
FUZZ_SAN     = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all \
               -fno-omit-frame-pointer
FUZZ_LOGS    = $(abspath $(FUZZ_BUILD))/san-logs

$(FUZZ_BUILD)/fuzz_scene: tests/fuzz/fuzz_scene.c tests/fuzz/fuzz_input.h $(LIB_SRC) $(HDRS)
	$(MAKE) CC=$(FUZZ_CC) BUILD=$(FUZZ_BUILD) OPT='-O1 -g' SAN='$(FUZZ_SAN)' $(FUZZ_BUILD)/liblevitator.a
	$(FUZZ_CC) $(WARN) -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -Iinclude -Itests/fuzz $(DEFS) -o $@ tests/fuzz/fuzz_scene.c $(FUZZ_BUILD)/liblevitator.a $(LDLIBS_ALL)

fuzz: $(FUZZ_BUILD)/fuzz_scene
	@mkdir -p $(FUZZ_BUILD)/corpus
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	$(FUZZ_BUILD)/fuzz_scene -max_total_time=$(FUZZ_SECONDS) -timeout=10 -max_len=16384 \
	    -rss_limit_mb=2048 -dict=tests/fuzz/scene.dict -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crash- \
	    $(FUZZ_BUILD)/corpus scenes tests/bad_scenes tests/fuzz/regress

.PHONY: fuzz

# ---- packaging --------------------------------------------------------------
# make install [PREFIX=/usr/local] [DESTDIR=]: the program, the static library,
# the public headers, scenes, data, shaders, the man page and levitator.pc.
# The installed program is built apart (BUILD/install-obj) with the installed
# shader and data folders compiled in, so it runs from any folder.
INST_BUILD   = $(BUILD)/install-tree
INST_DATADIR = $(PREFIX)/share/levitator
LEV_VERSION_STR = $(shell sed -n 's/^\#define LEV_VERSION "\(.*\)"/\1/p' include/levitator/version.h)

$(INST_BUILD)/levitator.pc: tools/levitator.pc.in include/levitator/version.h
	@mkdir -p $(dir $@)
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(LEV_VERSION_STR)|' -e 's|@PKGS@|$(PKGS)|' $< >$@.tmp
	mv $@.tmp $@

install-build:
	$(MAKE) BUILD=$(INST_BUILD) DEFS='-D_DEFAULT_SOURCE -DLEV_SHADER_DIR="\"$(INST_DATADIR)/shaders\"" -DLEV_DATA_DIR="\"$(INST_DATADIR)/data\""' \
	    $(INST_BUILD)/levitator $(INST_BUILD)/liblevitator.a

install: install-build $(INST_BUILD)/levitator.pc
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	    $(DESTDIR)$(PREFIX)/include/levitator $(DESTDIR)$(PREFIX)/share/man/man1 \
	    $(DESTDIR)$(INST_DATADIR)/scenes $(DESTDIR)$(INST_DATADIR)/data $(DESTDIR)$(INST_DATADIR)/shaders
	install -m 755 $(INST_BUILD)/levitator $(DESTDIR)$(PREFIX)/bin/levitator
	install -m 644 $(INST_BUILD)/liblevitator.a $(DESTDIR)$(PREFIX)/lib/liblevitator.a
	install -m 644 $(INST_BUILD)/levitator.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/levitator.pc
	install -m 644 include/levitator/*.h $(DESTDIR)$(PREFIX)/include/levitator/
	install -m 644 docs/levitator.1 $(DESTDIR)$(PREFIX)/share/man/man1/levitator.1
	install -m 644 scenes/*.yaml $(DESTDIR)$(INST_DATADIR)/scenes/
	cp -R data/. $(DESTDIR)$(INST_DATADIR)/data/
	if [ -d shaders ]; then cp -R shaders/. $(DESTDIR)$(INST_DATADIR)/shaders/; fi

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/levitator $(DESTDIR)$(PREFIX)/lib/liblevitator.a \
	    $(DESTDIR)$(PREFIX)/lib/pkgconfig/levitator.pc $(DESTDIR)$(PREFIX)/share/man/man1/levitator.1
	rm -rf $(DESTDIR)$(PREFIX)/include/levitator $(DESTDIR)$(INST_DATADIR)

.PHONY: install install-build uninstall

clean:
	rm -rf $(BUILD)

.PHONY: all deps demo test bench bench-render golden clean figures
