# levitator — build, test, demo.  On a fresh Debian 12 machine:
#     make demo    # installs the packages (apt-get, as root), builds, runs scenes/default.yaml
#     make test    # builds and runs every test
.SUFFIXES:

CC      ?= cc
PREFIX  ?= /usr/local
BUILD   ?= build
OPT     ?= -O2 -g
SAN     ?=
# The core (simulation, scenes, control, analysis, batches, CSV, JSON, PNG) needs only these:
CORE_PKGS   = ode gsl yaml-0.1 libpng json-c zlib
# The render layer (levitator-render.so, loaded on first use) adds these:
RENDER_PKGS = osmesa egl libavcodec libavformat libswscale libavutil plplot freetype2
# The FMU packer (levitator-pack.so, loaded by `levitator fmu` on first use)
# writes the zip and its modelDescription.xml with these (libxml2 maps ICU,
# libzip libcrypto: in no other command); tests/fmu/test_fmu.c reads FMUs with them.
PACK_PKGS   = libzip libxml-2.0
PKGS        = $(CORE_PKGS) $(RENDER_PKGS) $(PACK_PKGS)
TESTPKGS = cmocka

# Debian packages behind PKGS (and the tests, fonts and tools the project uses;
# python3-numpy for examples/python/identify_motor.py and python/levitator/gym.py).
APT_PKGS = build-essential pkg-config libode-dev libosmesa6-dev libgl1-mesa-dri \
           libegl-dev libegl-mesa0 \
           libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libpng-dev \
           libgsl-dev libyaml-dev libplplot-dev plplot-driver-cairo libfreetype-dev \
           fonts-dejavu-core libcmocka-dev time python3 python3-numpy \
           slurmctld slurmd slurm-client munge parallel \
           libjson-c-dev chromium python3-websocket zlib1g-dev \
           poppler-utils librsvg2-bin libzip-dev libxml2-dev

WARN    = -std=c11 -Wall -Wextra -Wpedantic -Wmissing-prototypes -Wstrict-prototypes \
          -Wvla -Werror
DEFS    = -D_DEFAULT_SOURCE -DLEV_SHADER_DIR='"$(abspath shaders)"' \
          -DLEV_DATA_DIR='"$(abspath data)"'
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CORE_LIBS  = $(shell pkg-config --libs $(CORE_PKGS) 2>/dev/null) -ldl -lpthread -lm $(LDLIBS)
# what liblevitator.a (CORE + RENDER) and so the render module link with
LIB_LIBS   = $(shell pkg-config --libs $(CORE_PKGS) $(RENDER_PKGS) 2>/dev/null) -ldl -lpthread -lm $(LDLIBS)
PACK_LIBS  = $(shell pkg-config --libs $(PACK_PKGS) 2>/dev/null) $(CORE_LIBS)
# Every object is position independent: one object set makes the program, the
# static archive (usable from a shared object), liblevitator.so and the module.
# Hidden by default: a shared object exports only what is marked LEV_API
# (levitator/export.h; the module's levr_module), src/liblevitator.map.
PIC        = -fPIC -fno-semantic-interposition -fvisibility=hidden
CFLAGS_ALL = $(WARN) $(OPT) $(SAN) $(PIC) -ffp-contract=off -fno-fast-math -Iinclude -Isrc \
             $(DEFS) $(PKG_CFLAGS) $(CFLAGS)
LDLIBS_ALL = $(PKG_LIBS) -ldl -lpthread -lm $(LDLIBS)
# Where the program looks for levitator-render.so after its own folder
# (docs/design.md, Layers and interfaces); install-build sets PREFIX/lib/levitator.
MODULE_DIR ?= $(abspath $(BUILD))

# Sources live in one folder per layer (src/LAYER/LAYER_*.c, src/render/gl/); the
# program's entry point is src/cli/main.c. The parts follow the folders
# (docs/design.md, Layers and interfaces):
#   RENDER: src/render/*.c, src/render/gl, src/plot and the embedded shaders: built
#           into levitator-render.so (render_module.c is its entry table);
#   LOADER: src/render/load, the forwarders that dlopen that module on first use
#           (generated from src/render/render_api.def): in the program and
#           liblevitator.so, not in the archive;
#   CLI:    src/cli, the program's commands: in the program only;
#   PACK:   src/pack, the FMU packer (zip, XML): built into levitator-pack.so,
#           which `levitator fmu` opens on first use (pack_module.c its entry table);
#   CORE:   every other folder.
# liblevitator.a = CORE + RENDER (no module needed); liblevitator.so = CORE +
# LOADER; the program = CLI + CORE + LOADER, linked with CORE_PKGS only;
# levitator-pack.so = PACK over the archive, linked with PACK_PKGS.
SRC_ALL    = $(wildcard src/*/*.c src/*/*/*.c)
RENDER_DIRS = src/render/ src/render/gl/ src/plot/
RENDER_SRC = $(foreach d,$(RENDER_DIRS),$(wildcard $(d)*.c))
LOADER_SRC = $(wildcard src/render/load/*.c)
CLI_SRC    = $(wildcard src/cli/*.c)
PACK_DIRS  = src/pack/
PACK_SRC   = $(foreach d,$(PACK_DIRS),$(wildcard $(d)*.c))
# the FMI binaries' own code (src/fmu: the FMU block below), in neither the program nor the libraries
FMU_BIN_SRC = src/fmu/fmu_inst.c src/fmu/fmu_fmi2.c src/fmu/fmu_fmi3.c
CORE_SRC   = $(filter-out src/render/% src/plot/% src/cli/% src/pack/% $(FMU_BIN_SRC),$(SRC_ALL))
LIB_SRC    = $(CORE_SRC) $(RENDER_SRC)
SHADERS  = $(wildcard shaders/*.vert shaders/*.frag)
GEN_OBJ  = $(BUILD)/obj/gen/shaders.o
# the HTML report's embedded CSS and JS belong to the core (src/report)
REPORT_GEN_OBJ = $(BUILD)/obj/gen/report_assets.o
CORE_OBJ   = $(CORE_SRC:src/%.c=$(BUILD)/obj/%.o) $(REPORT_GEN_OBJ)
RENDER_OBJ = $(RENDER_SRC:src/%.c=$(BUILD)/obj/%.o) $(GEN_OBJ)
LOADER_OBJ = $(LOADER_SRC:src/%.c=$(BUILD)/obj/%.o)
CLI_OBJ    = $(CLI_SRC:src/%.c=$(BUILD)/obj/%.o)
PACK_OBJ   = $(PACK_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB_OBJ    = $(CORE_OBJ) $(RENDER_OBJ)
MODULE     = $(BUILD)/levitator-render.so
PACK_MODULE = $(BUILD)/levitator-pack.so
# liblevitator.so.MAJOR -> .so.MAJOR.MINOR.PATCH, from include/levitator/version.h
LEV_VERSION_STR = $(shell sed -n 's/^\#define LEV_VERSION "\(.*\)"/\1/p' include/levitator/version.h)
SO_MAJOR   = $(firstword $(subst ., ,$(LEV_VERSION_STR)))
SO_REAL    = liblevitator.so.$(LEV_VERSION_STR)
SO_NAME    = liblevitator.so.$(SO_MAJOR)
TEST_SRC = $(wildcard tests/*/test_*.c)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
HDRS     = $(wildcard include/levitator/*.h src/*/*.h src/*/*/*.h tests/*.h tests/fuzz/*.h)
# Header dependencies: each compile writes the headers it read (-MMD -MP) next
# to its object (obj/X.d) or, for the programs of tests/ and bench/, under
# BUILD/dep/; a header edit rebuilds only what includes it (tests/cli/test_deps.sh).
DEPFLAGS = -MMD -MP
DEPS_STAMP = $(BUILD)/.deps-ok

all: $(BUILD)/levitator $(MODULE) $(BUILD)/liblevitator.a $(BUILD)/liblevitator.so

# ---- dependencies -----------------------------------------------------------
deps: $(DEPS_STAMP)
$(DEPS_STAMP):
	@sh tools/deps.sh $(APT_PKGS)
	@mkdir -p $(BUILD) && touch $@

# ---- build ------------------------------------------------------------------
# Objects depend on the flags they are compiled with: a change of OPT, SAN,
# DEFS, CFLAGS or MODULE_DIR (make install PREFIX=B after PREFIX=A) rewrites
# BUILD/.config and so rebuilds them.
CONFIG_STAMP = $(BUILD)/.config
CONFIG_NOW   = $(CC) $(WARN) $(OPT) $(SAN) $(PIC) $(DEFS) $(DEPFLAGS) $(CFLAGS) $(LDLIBS) $(MODULE_DIR)
# (not under make -n, which changes nothing)
ifeq ($(findstring n,$(firstword -$(MAKEFLAGS))),)
ifneq ($(CONFIG_NOW),$(file <$(CONFIG_STAMP)))
$(shell mkdir -p $(BUILD))
$(file >$(CONFIG_STAMP),$(CONFIG_NOW))
endif
endif

$(BUILD)/obj/%.o: src/%.c $(CONFIG_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -c $< -o $@

# GLSL sources embedded into the library (the binary needs no shaders/ at run time).
$(BUILD)/gen/shaders.c: $(SHADERS) shaders/embed.sh
	@mkdir -p $(dir $@)
	sh shaders/embed.sh $@ $(SHADERS)

$(BUILD)/obj/gen/shaders.o: $(BUILD)/gen/shaders.c $(CONFIG_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -c $< -o $@

# The HTML report's CSS and JS, embedded the same way (src/report/embed.sh).
$(BUILD)/gen/report_assets.c: src/report/report.css src/report/report.js src/report/embed.sh
	@mkdir -p $(dir $@)
	sh src/report/embed.sh $@ src/report/report.css src/report/report.js

$(BUILD)/obj/gen/report_assets.o: $(BUILD)/gen/report_assets.c $(CONFIG_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -c $< -o $@

$(BUILD)/liblevitator.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $(LIB_OBJ)

# The module: the render objects and, from the archive, private copies of the
# core code they call (outputs, PNG, render checks, transfer functions); the
# version script exports levr_module only. -z defs: nothing left to resolve
# from whoever loads it (the program, or liblevitator.so opened by ctypes).
$(MODULE): $(RENDER_OBJ) $(BUILD)/liblevitator.a src/render/render_module.map
	$(CC) -shared $(OPT) $(SAN) -Wl,-soname,levitator-render.so -Wl,-z,defs \
	    -Wl,--version-script=src/render/render_module.map -o $@.tmp \
	    $(RENDER_OBJ) $(BUILD)/liblevitator.a $(LIB_LIBS)
	mv $@.tmp $@

$(BUILD)/$(SO_REAL): $(CORE_OBJ) $(LOADER_OBJ) src/liblevitator.map
	$(CC) -shared $(OPT) $(SAN) -Wl,-soname,$(SO_NAME) -Wl,-z,defs \
	    -Wl,--version-script=src/liblevitator.map -o $@ \
	    $(CORE_OBJ) $(LOADER_OBJ) $(CORE_LIBS)
$(BUILD)/$(SO_NAME): $(BUILD)/$(SO_REAL)
	ln -sf $(SO_REAL) $@
$(BUILD)/liblevitator.so: $(BUILD)/$(SO_NAME)
	ln -sf $(SO_NAME) $@

# The program links the core only; the module is built beside it (it is found
# next to the program first).
$(BUILD)/levitator: $(CLI_OBJ) $(CORE_OBJ) $(LOADER_OBJ) | $(MODULE)
	$(CC) $(OPT) $(SAN) -o $@ $(CLI_OBJ) $(CORE_OBJ) $(LOADER_OBJ) $(CORE_LIBS)

$(LOADER_OBJ): CFLAGS_ALL += -DLEV_MODULE_DIR='"$(MODULE_DIR)"'

# ---- FMU (FMI 2.0 / 3.0 Co-Simulation; docs/design.md, "FMU") -----------------
# levitator-fmi2.so / levitator-fmi3.so: the FMI layer (src/fmu) over the PIC
# archive, exporting exactly the FMI functions of its version (src/fmu/fmu2.map,
# fmu3.map); ODE, GSL, libyaml, ... stay shared libraries (Debian's .a are not
# PIC), found through the run path $ORIGIN (DT_RPATH, so that it also serves
# their own dependencies) where `levitator fmu` bundles them beside it.
# `make fmu` packs scenes/default.yaml into build/levitator.fmu.
FMU_BINS = $(BUILD)/levitator-fmi2.so $(BUILD)/levitator-fmi3.so
# levitator-pack.so: the packer (src/pack) over the archive (its own copies of
# fmu_vars.c and what that calls), exporting levp_module only; the one object
# linked with libzip and libxml2. `levitator fmu` finds it as it finds the
# renderer (beside the program, PROGRAM/../lib/levitator, MODULE_DIR).
$(PACK_MODULE): $(PACK_OBJ) $(BUILD)/liblevitator.a src/pack/pack_module.map
	$(CC) -shared $(OPT) $(SAN) -Wl,-soname,levitator-pack.so -Wl,-z,defs -Wl,--as-needed \
	    -Wl,--version-script=src/pack/pack_module.map -o $@.tmp \
	    $(PACK_OBJ) $(BUILD)/liblevitator.a $(PACK_LIBS)
	mv $@.tmp $@
FMU_INST_OBJ = $(BUILD)/obj/fmu/fmu_inst.o
$(BUILD)/levitator-fmi%.so: $(BUILD)/obj/fmu/fmu_fmi%.o $(FMU_INST_OBJ) $(BUILD)/liblevitator.a src/fmu/fmu%.map
	$(CC) -shared $(OPT) $(SAN) -Wl,-soname,levitator.so -Wl,-z,defs -Wl,-Bsymbolic \
	    -Wl,--version-script=src/fmu/fmu$*.map -Wl,--as-needed -Wl,--disable-new-dtags \
	    -Wl,-rpath,'$$ORIGIN' -o $@.tmp $< $(FMU_INST_OBJ) $(BUILD)/liblevitator.a $(CORE_LIBS)
	mv $@.tmp $@
.SECONDARY: $(BUILD)/obj/fmu/fmu_fmi2.o $(BUILD)/obj/fmu/fmu_fmi3.o $(FMU_INST_OBJ)
$(BUILD)/obj/cli/cli_fmu.o: CFLAGS_ALL += -DLEV_FMU_DIR='"$(MODULE_DIR)"'
$(BUILD)/levitator.fmu: $(BUILD)/levitator $(FMU_BINS) $(PACK_MODULE) scenes/default.yaml
	$(BUILD)/levitator fmu scenes/default.yaml -o $@
fmu: $(BUILD)/levitator.fmu
all: $(FMU_BINS) $(PACK_MODULE)
test: $(PACK_MODULE)
# the importer test (tests/fmu/test_fmu.c) unzips and reads FMUs itself
$(BUILD)/tests/fmu/test_fmu: $(FMU_BINS) $(PACK_MODULE) $(BUILD)/levitator
.PHONY: fmu

# the headers each object, test and bench program was compiled from (DEPFLAGS)
-include $(LIB_OBJ:.o=.d) $(LOADER_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(PACK_OBJ:.o=.d) $(FMU_BIN_SRC:src/%.c=$(BUILD)/obj/%.d) \
         $(wildcard $(BUILD)/dep/*.d $(BUILD)/dep/tests/*/*.d)

$(BUILD)/tests/%: tests/%.c $(BUILD)/liblevitator.a
	@mkdir -p $(dir $@) $(dir $(BUILD)/dep/tests/$*)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -MF $(BUILD)/dep/tests/$*.d -Itests -o $@ $< $(BUILD)/liblevitator.a $(LDLIBS_ALL) \
	    $(shell pkg-config --libs $(TESTPKGS) 2>/dev/null)

# ---- examples: your own controller (examples/controllers/) --------------------
EXAMPLES = $(BUILD)/examples/controllers/pid_plugin.so $(BUILD)/examples/controllers/echo_controller
# and the shared library that examples/python/*.py load through python/levitator
examples: $(EXAMPLES) $(BUILD)/liblevitator.so
# -ffp-contract=off as for the library: the plugin PID does the built-in's arithmetic
$(BUILD)/examples/controllers/pid_plugin.so: examples/controllers/pid_plugin.c include/levitator/controller.h
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) $(SAN) -ffp-contract=off -fPIC -shared -Iinclude -o $@ $<
$(BUILD)/examples/controllers/echo_controller: examples/controllers/echo_controller.c
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) $(SAN) -D_DEFAULT_SOURCE -o $@ $<

# ---- use --------------------------------------------------------------------
demo: $(BUILD)/levitator $(MODULE)
	@mkdir -p renders
	$(BUILD)/levitator run scenes/default.yaml --csv renders/default.csv \
	    --events renders/default-events.csv --video renders/default.mp4 \
	    --snapshot 1.5=renders/default.png
	@echo "demo: wrote renders/default.csv, default-events.csv, default.mp4, default.png"

# A rig calibrated end to end (README, "Calibrate to your rig"): a FloatShield
# log made by the simulator's sensor model, fitted from 30 % off, replayed.
fit-demo: $(BUILD)/levitator $(MODULE)
	sh examples/fit/floatshield_demo.sh $(BUILD)/levitator renders/fit

test: $(BUILD)/levitator $(MODULE) $(BUILD)/liblevitator.so $(TEST_BIN) $(EXAMPLES)
	@sh tests/run.sh $(BUILD)

# Figures of the paper, regenerated from the equations (docs/design.md, "Analysis").
FIG = renders/figures
# the program that draws them and the folder of its CSVs (a test passes the
# binary it tests, so that `make figures` never rebuilds it with other flags)
FIG_LEV ?= $(BUILD)/levitator
FIG_TMP ?= $(BUILD)/figures
# The paper's model (eq. 28) as printed needs 0.0346 omega > 24.34, omega > 703 rad/s,
# v > 4.62 V to lift the sphere: at these pulses (3.0-3.55 V) it stays on the grille.
# In deviations from the hover point (--model paper-deviation) it lifts, as in the
# paper's Figs. 9-10.
FIG_LABELS = nonlinear (3D),linear (Jacobian),paper model (eq. 28) as printed: lifts above 4.62 V,paper model (eq. 28) in deviations from hover
FIG_MODELS = nonlinear linear paper-linear paper-deviation
figures: $(FIG_LEV)
	@mkdir -p $(FIG) $(FIG_TMP)
	$(FIG_LEV) identify --intercept --plot $(FIG)/fig04_06_motor_fits.png \
	    --spinup $(FIG)/fig05_motor_spinup.png >/dev/null
	$(FIG_LEV) analyze scenes/paper_pulse.yaml --bode $(FIG)/fig12_bode.png \
	    --rlocus $(FIG)/fig11_rlocus_correct.png >/dev/null
	$(FIG_LEV) analyze scenes/paper_pulse.yaml --paper \
	    --rlocus $(FIG)/fig11_rlocus_paper.png >/dev/null
	@for s in paper_pulse paper_pulse_train; do \
	    for m in $(FIG_MODELS); do \
	        $(FIG_LEV) run scenes/$$s.yaml --model $$m --quiet --set output.csv_period=0.01 \
	            --csv $(FIG_TMP)/$$s-$$m.csv || exit 1; \
	    done; \
	done
	$(FIG_LEV) plot $(foreach m,$(FIG_MODELS),$(FIG_TMP)/paper_pulse-$(m).csv) \
	    --labels "$(FIG_LABELS)" \
	    --title "Single pulse, four models (cf. paper Fig. 9)" \
	    --out $(FIG)/fig09_pulse.png
	$(FIG_LEV) plot $(foreach m,$(FIG_MODELS),$(FIG_TMP)/paper_pulse_train-$(m).csv) \
	    --labels "$(FIG_LABELS)" \
	    --title "Pulse train, four models (cf. paper Fig. 10)" \
	    --out $(FIG)/fig10_pulse_train.png
	@for f in paper gap_flow; do \
	    $(FIG_LEV) run scenes/paper_pulse.yaml --set fan.model=$$f --quiet \
	        --set output.csv_period=0.01 --csv $(FIG_TMP)/mismatch_pulse-$$f.csv || exit 1; \
	done
	$(FIG_LEV) plot $(FIG_TMP)/mismatch_pulse-paper.csv \
	    $(FIG_TMP)/mismatch_pulse-gap_flow.csv \
	    --labels "paper law: C #gw#u2#d and drag -B|v|v,gap flow: k#dL#u s|s| (same hover)" \
	    --title "The paper's pulse, two laws of the air (same hover)" \
	    --out $(FIG)/fig_mismatch_pulse.png
	@echo "figures: wrote $(FIG)/*.png"

$(BUILD)/bench_%: bench/bench_%.c $(BUILD)/liblevitator.a
	@mkdir -p $(dir $@) $(BUILD)/dep
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -MF $(BUILD)/dep/bench_$*.d -o $@ $< $(BUILD)/liblevitator.a $(LDLIBS_ALL)

# The start-up floor: ODE, GSL and libyaml only (bench/bench_startup.c runs it).
$(BUILD)/bench_startup_min: bench/bench_startup_min.c
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) -o $@ $< $(shell pkg-config --cflags --libs ode gsl yaml-0.1 2>/dev/null)
$(BUILD)/bench_startup: bench/bench_startup.c
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) -D_DEFAULT_SOURCE -o $@ $<

BENCH_BIN = $(patsubst bench/%.c,$(BUILD)/%,$(wildcard bench/bench_*.c))
bench: $(EXAMPLES) $(BUILD)/liblevitator.so
bench: $(BUILD)/levitator $(MODULE) $(BENCH_BIN)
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
	$(MAKE) BUILD=$(ASAN_BUILD) OPT='-O1 -g' SAN='$(ASAN_SAN)' all examples $(TEST_SRC:tests/%.c=$(ASAN_BUILD)/tests/%)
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
	    -Iinclude -Isrc -Itests/fuzz $(DEFS) -o $@ tests/fuzz/fuzz_scene.c $(FUZZ_BUILD)/liblevitator.a $(LDLIBS_ALL)

fuzz: $(FUZZ_BUILD)/fuzz_scene
	@mkdir -p $(FUZZ_BUILD)/corpus
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	$(FUZZ_BUILD)/fuzz_scene -max_total_time=$(FUZZ_SECONDS) -timeout=10 -max_len=16384 \
	    -rss_limit_mb=2048 -dict=tests/fuzz/scene.dict -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crash- \
	    $(FUZZ_BUILD)/corpus scenes tests/bad_scenes tests/fuzz/regress

# make fuzz-yaml [FUZZ_SECONDS=60]: the YAML loader against libyaml's own
# loader (tests/fuzz/fuzz_yaml.c: same tree, same refusals), seeded with the
# scenes, bad scenes and sweep files.
$(FUZZ_BUILD)/fuzz_yaml: tests/fuzz/fuzz_yaml.c tests/fuzz/yaml_same.h src/util/util_yaml.c src/util/util_yaml.h
	@mkdir -p $(FUZZ_BUILD)
	$(FUZZ_CC) $(WARN) -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -Isrc -Itests/fuzz $(DEFS) -o $@ tests/fuzz/fuzz_yaml.c src/util/util_yaml.c -lyaml

fuzz-yaml: $(FUZZ_BUILD)/fuzz_yaml
	@mkdir -p $(FUZZ_BUILD)/corpus_yaml
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	$(FUZZ_BUILD)/fuzz_yaml -max_total_time=$(FUZZ_SECONDS) -timeout=10 -max_len=16384 \
	    -rss_limit_mb=2048 -dict=tests/fuzz/scene.dict -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crash-yaml- \
	    $(FUZZ_BUILD)/corpus_yaml scenes tests/bad_scenes sweeps

# make fuzz-batch [FUZZ_SECONDS=60]: the same for the batch layer's readers
# (tests/fuzz/fuzz_batch.c: the sweep-file parser, the summary.json and
# sweep.json readers of --collect and report), seeded with
# tests/fuzz/corpus_batch/ and tests/fuzz/regress_batch/ (a crash input goes
# there once fixed: tests/batch/test_fuzz_batch_regress.c loads each).
$(FUZZ_BUILD)/fuzz_batch: tests/fuzz/fuzz_batch.c tests/fuzz/fuzz_batch.h $(LIB_SRC) $(HDRS)
	$(MAKE) CC=$(FUZZ_CC) BUILD=$(FUZZ_BUILD) OPT='-O1 -g' SAN='$(FUZZ_SAN)' $(FUZZ_BUILD)/liblevitator.a
	$(FUZZ_CC) $(WARN) -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -Iinclude -Isrc -Itests/fuzz $(DEFS) $(PKG_CFLAGS) -o $@ tests/fuzz/fuzz_batch.c $(FUZZ_BUILD)/liblevitator.a $(LDLIBS_ALL)

# fuzz_batch_json: the summary.json reader alone (the selector fixed to 'J')
$(FUZZ_BUILD)/fuzz_batch_json: $(FUZZ_BUILD)/fuzz_batch
	$(FUZZ_CC) $(WARN) -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -DLEV_FUZZ_SELECT="'J'" \
	    -Iinclude -Isrc -Itests/fuzz $(DEFS) $(PKG_CFLAGS) -o $@ tests/fuzz/fuzz_batch.c $(FUZZ_BUILD)/liblevitator.a $(LDLIBS_ALL)

fuzz-batch-json: $(FUZZ_BUILD)/fuzz_batch_json
	@mkdir -p $(FUZZ_BUILD)/corpus_json
	for f in tests/fuzz/corpus_batch/summary* tests/fuzz/corpus_batch/meta*; do tail -c +2 $$f > $(FUZZ_BUILD)/corpus_json/$$(basename $$f); done
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	$(FUZZ_BUILD)/fuzz_batch_json -max_total_time=$(FUZZ_SECONDS) -timeout=10 -max_len=65536 \
	    -rss_limit_mb=2048 -dict=tests/fuzz/batch.dict -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crash-json- \
	    $(FUZZ_BUILD)/corpus_json

fuzz-batch: $(FUZZ_BUILD)/fuzz_batch
	@mkdir -p $(FUZZ_BUILD)/corpus_batch
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	$(FUZZ_BUILD)/fuzz_batch -max_total_time=$(FUZZ_SECONDS) -timeout=10 -max_len=16384 \
	    -rss_limit_mb=2048 -dict=tests/fuzz/batch.dict -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crash-batch- \
	    $(FUZZ_BUILD)/corpus_batch tests/fuzz/corpus_batch tests/fuzz/regress_batch

.PHONY: fuzz fuzz-batch fuzz-batch-json fuzz-yaml

# make fuzz-answer [FUZZ_SECONDS=60]: the same for the external controller's
# answer parser (tests/fuzz/fuzz_answer.c); regressions in tests/fuzz/regress_answer/
# (tests/control/test_answer.c parses each).
$(FUZZ_BUILD)/fuzz_answer: tests/fuzz/fuzz_answer.c $(LIB_SRC) $(HDRS)
	$(MAKE) CC=$(FUZZ_CC) BUILD=$(FUZZ_BUILD) OPT='-O1 -g' SAN='$(FUZZ_SAN)' $(FUZZ_BUILD)/liblevitator.a
	$(FUZZ_CC) $(WARN) -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -Iinclude -Isrc -Itests/fuzz $(DEFS) -o $@ tests/fuzz/fuzz_answer.c $(FUZZ_BUILD)/liblevitator.a $(LDLIBS_ALL)

fuzz-answer: $(FUZZ_BUILD)/fuzz_answer
	@mkdir -p $(FUZZ_BUILD)/corpus_answer
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	$(FUZZ_BUILD)/fuzz_answer -max_total_time=$(FUZZ_SECONDS) -timeout=10 -max_len=8192 \
	    -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crash-answer- \
	    $(FUZZ_BUILD)/corpus_answer tests/fuzz/regress_answer

.PHONY: fuzz-answer

# ---- packaging --------------------------------------------------------------
# make install [PREFIX=/usr/local] [DESTDIR=]: the program, the rendering module
# (PREFIX/lib/levitator/levitator-render.so), what `levitator fmu` needs (the
# FMI binaries levitator-fmi2.so, levitator-fmi3.so and the packer
# levitator-pack.so, also in PREFIX/lib/levitator), the shared library (soname
# liblevitator.so.MAJOR) and the static archive, the public headers, scenes,
# data, shaders, the man page and levitator.pc. The installed program is built
# apart (BUILD/install-tree) with the installed shader, data and module folders
# compiled in, so it runs from any folder; the objects there are rebuilt when
# PREFIX changes (BUILD/.config), and levitator.pc is written by each install,
# for its PREFIX.
INST_BUILD   = $(BUILD)/install-tree
INST_DATADIR = $(PREFIX)/share/levitator
INST_LIBDIR  = $(PREFIX)/lib
INST_MODDIR  = $(INST_LIBDIR)/levitator
# The static archive's link line is the one the program and the module are
# linked with (pkg-config --libs of every dependency, as found on this
# machine): it goes to Libs.private, after -Wl,-Bdynamic so that a link which
# asks for the archive (-Wl,-Bstatic before the pkg-config output) still takes
# the dependencies' shared libraries.
PC_LIBS_PRIVATE = -Wl,-Bdynamic $(shell pkg-config --libs $(CORE_PKGS) $(RENDER_PKGS) 2>/dev/null) -ldl -lpthread -lm

# The Python package (python/levitator) where Debian's /usr/bin/python3 looks:
# PREFIX/lib/python3.X/dist-packages (on sys.path for /usr/local and /usr).
PYVER ?= $(shell /usr/bin/python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null || echo 3)
PYDIR ?= $(PREFIX)/lib/python$(PYVER)/dist-packages

install-build:
	$(MAKE) BUILD=$(INST_BUILD) MODULE_DIR='$(INST_MODDIR)' \
	    DEFS='-D_DEFAULT_SOURCE -DLEV_SHADER_DIR="\"$(INST_DATADIR)/shaders\"" -DLEV_DATA_DIR="\"$(INST_DATADIR)/data\""' \
	    $(INST_BUILD)/levitator $(INST_BUILD)/levitator-render.so $(INST_BUILD)/liblevitator.a \
	    $(INST_BUILD)/$(SO_REAL) \
	    $(INST_BUILD)/levitator-fmi2.so $(INST_BUILD)/levitator-fmi3.so $(INST_BUILD)/levitator-pack.so

install: install-build
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(INST_LIBDIR)/pkgconfig $(DESTDIR)$(INST_MODDIR) \
	    $(DESTDIR)$(PREFIX)/include/levitator $(DESTDIR)$(PREFIX)/share/man/man1 \
	    $(DESTDIR)$(INST_DATADIR)/scenes $(DESTDIR)$(INST_DATADIR)/data $(DESTDIR)$(INST_DATADIR)/shaders
	install -m 755 $(INST_BUILD)/levitator $(DESTDIR)$(PREFIX)/bin/levitator
	install -m 755 $(INST_BUILD)/levitator-render.so $(DESTDIR)$(INST_MODDIR)/levitator-render.so
	install -m 755 $(INST_BUILD)/levitator-fmi2.so $(INST_BUILD)/levitator-fmi3.so \
	    $(INST_BUILD)/levitator-pack.so $(DESTDIR)$(INST_MODDIR)/
	install -m 755 $(INST_BUILD)/$(SO_REAL) $(DESTDIR)$(INST_LIBDIR)/$(SO_REAL)
	ln -sf $(SO_REAL) $(DESTDIR)$(INST_LIBDIR)/$(SO_NAME)
	ln -sf $(SO_NAME) $(DESTDIR)$(INST_LIBDIR)/liblevitator.so
	install -m 644 $(INST_BUILD)/liblevitator.a $(DESTDIR)$(INST_LIBDIR)/liblevitator.a
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(LEV_VERSION_STR)|' \
	    -e 's|@LIBS_PRIVATE@|$(PC_LIBS_PRIVATE)|' tools/levitator.pc.in \
	    >$(DESTDIR)$(INST_LIBDIR)/pkgconfig/levitator.pc.tmp
	mv $(DESTDIR)$(INST_LIBDIR)/pkgconfig/levitator.pc.tmp $(DESTDIR)$(INST_LIBDIR)/pkgconfig/levitator.pc
	install -m 644 include/levitator/*.h $(DESTDIR)$(PREFIX)/include/levitator/
	install -m 644 docs/levitator.1 $(DESTDIR)$(PREFIX)/share/man/man1/levitator.1
	install -m 644 scenes/*.yaml $(DESTDIR)$(INST_DATADIR)/scenes/
	cp -R data/. $(DESTDIR)$(INST_DATADIR)/data/
	if [ -d shaders ]; then cp -R shaders/. $(DESTDIR)$(INST_DATADIR)/shaders/; fi
	install -d $(DESTDIR)$(PYDIR)/levitator
	install -m 644 python/levitator/*.py $(DESTDIR)$(PYDIR)/levitator/

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/levitator $(DESTDIR)$(INST_LIBDIR)/liblevitator.a \
	    $(DESTDIR)$(INST_LIBDIR)/$(SO_REAL) $(DESTDIR)$(INST_LIBDIR)/$(SO_NAME) \
	    $(DESTDIR)$(INST_LIBDIR)/liblevitator.so $(DESTDIR)$(INST_MODDIR)/levitator-render.so \
	    $(DESTDIR)$(INST_MODDIR)/levitator-fmi2.so $(DESTDIR)$(INST_MODDIR)/levitator-fmi3.so \
	    $(DESTDIR)$(INST_MODDIR)/levitator-pack.so \
	    $(DESTDIR)$(INST_LIBDIR)/pkgconfig/levitator.pc $(DESTDIR)$(PREFIX)/share/man/man1/levitator.1
	-rmdir $(DESTDIR)$(INST_MODDIR) 2>/dev/null
	rm -rf $(DESTDIR)$(PREFIX)/include/levitator $(DESTDIR)$(INST_DATADIR) $(DESTDIR)$(PYDIR)/levitator

.PHONY: install install-build uninstall

clean:
	rm -rf $(BUILD)

.PHONY: all deps demo fit-demo test bench bench-render golden clean figures examples
