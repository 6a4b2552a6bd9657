#!/bin/sh
# Start-up: a command that draws nothing never maps the rendering stack
# (docs/design.md, Layers and interfaces). The dynamic linker's own log
# (LD_DEBUG=libs, also for forked workers) names every library it loads; none
# of OSMesa, EGL, Mesa's gallium/LLVM, libav*, PLplot, FreeType nor our
# levitator-render.so may be in it for a CSV/events run, analyze or identify
# without plots, levitator test, a sweep without video, --version. Nor
# the FMU packer's: levitator-pack.so, libzip (and its libcrypto), libxml2
# (and its ICU) are for `levitator fmu` only. A run that draws does load the
# render module and `levitator fmu` the packer (so the test would see a
# loader that never loads anything), and the CSV run stays within the
# memory budget.
. "$(dirname "$0")/lib.sh"

heavy='levitator-render\.so\|levitator-pack\.so\|libzip\|libxml2\|libicu\|libcrypto\|libOSMesa\|libEGL\|libgallium\|libLLVM\|swrast_dri\|libavcodec\|libavformat\|libswscale\|libavutil\|libplplot\|libfreetype\|libcairo'

# no_render NAME CMD...: CMD exits 0 and loads nothing of the above
no_render() {
    name=$1; shift
    if LD_DEBUG=libs timeout 60 "$@" >"$TMP/out" 2>"$TMP/ld"; then
        if grep -q 'calling init' "$TMP/ld"; then
            if grep "$heavy" "$TMP/ld" | grep -q .; then
                fail "$name loads no rendering or packing library" "$(grep "$heavy" "$TMP/ld" | head -n 5)"
            else
                pass "$name loads no rendering or packing library"
            fi
        else
            fail "$name: LD_DEBUG=libs logged nothing" "$(head -c 300 "$TMP/ld")"
        fi
    else
        fail "$name runs" "$(tail -n 5 "$TMP/ld")"
    fi
}

no_render "--version" "$LEV" --version
no_render "run --csv --events (0.1 s)" "$LEV" run scenes/hover.yaml --set duration=0.1 \
    --csv "$TMP/a.csv" --events "$TMP/a-ev.csv" --quiet
no_render "run --csv of a closed loop" "$LEV" run scenes/pid_setpoints.yaml --set duration=0.2 \
    --csv /dev/null --quiet
no_render "analyze --json" "$LEV" analyze scenes/paper_pulse.yaml --json
no_render "identify --json" "$LEV" identify --json
no_render "test (a scenario, its expectations)" "$LEV" test tests/scenarios/cap_pins_at_9v.yaml --jobs 1
mkdir -p "$TMP/sw"
cp scenes/wall_contact.yaml "$TMP/sw/wall.yaml"
printf 'scene: wall.yaml\nset: {duration: 0.2}\ngrid:\n  motor.v_max: [6.0, 9.0]\noutputs: [csv, events]\n' >"$TMP/sw/sweep.yaml"
no_render "sweep without video (2 cases, 2 workers)" "$LEV" sweep "$TMP/sw/sweep.yaml" --out "$TMP/sw/out" --jobs 2
no_render "imgdiff (PNG only)" "$LEV" imgdiff tests/golden/mid_tube.png tests/golden/mid_tube.png

# drawing loads the module and a GL library
if LD_DEBUG=libs timeout 120 "$LEV" run scenes/hover.yaml --set duration=0.2 --set render.width=160 \
    --set render.height=120 --snapshot 0.1="$TMP/s.png" --quiet >"$TMP/out" 2>"$TMP/ld"; then
    grep 'calling init' "$TMP/ld" | grep -q 'levitator-render\.so' &&
        grep 'calling init' "$TMP/ld" | grep -q 'libOSMesa\|libEGL' &&
        [ -s "$TMP/s.png" ] && pass "a snapshot loads levitator-render.so and a GL library" ||
        fail "a snapshot loads levitator-render.so and a GL library" "$(grep 'calling init' "$TMP/ld" | tail -n 5)"
else
    fail "a run with --snapshot" "$(grep -v '^ *[0-9]*:' "$TMP/ld" | tail -n 5)"
fi
if LD_DEBUG=libs timeout 120 "$LEV" analyze scenes/paper_pulse.yaml --bode "$TMP/b.png" \
    >"$TMP/out" 2>"$TMP/ld"; then
    grep 'calling init' "$TMP/ld" | grep -q 'libplplot' && [ -s "$TMP/b.png" ] &&
        pass "analyze --bode loads PLplot through the module" ||
        fail "analyze --bode loads PLplot through the module"
else
    fail "analyze --bode" "$(grep -v '^ *[0-9]*:' "$TMP/ld" | tail -n 5)"
fi

# levitator fmu loads the packer, and libzip and libxml2 through it
if LD_DEBUG=libs timeout 120 "$LEV" fmu scenes/default.yaml -o "$TMP/x.fmu" >"$TMP/out" 2>"$TMP/ld"; then
    grep 'calling init' "$TMP/ld" | grep -q 'levitator-pack\.so' &&
        grep 'calling init' "$TMP/ld" | grep -q 'libzip' &&
        grep 'calling init' "$TMP/ld" | grep -q 'libxml2' && [ -s "$TMP/x.fmu" ] &&
        pass "levitator fmu loads levitator-pack.so, libzip and libxml2" ||
        fail "levitator fmu loads levitator-pack.so, libzip and libxml2" "$(grep 'calling init' "$TMP/ld" | tail -n 5)"
else
    fail "levitator fmu" "$(grep -v '^ *[0-9]*:' "$TMP/ld" | tail -n 5)"
fi

# the program and liblevitator.so link only the core's libraries
if command -v readelf >/dev/null 2>&1; then
    if readelf -d "$LEV" | grep NEEDED | grep -q 'OSMesa\|EGL\|avcodec\|plplot\|freetype'; then
        fail "the program needs no rendering library" "$(readelf -d "$LEV" | grep NEEDED)"
    else
        pass "the program needs no rendering library"
    fi
    so="$(dirname "$LEV")/liblevitator.so"
    for f in "$LEV" "$so"; do
        [ -e "$f" ] || { fail "$(basename "$f") exists"; continue; }
        if readelf -d "$f" | grep NEEDED | grep -q 'libzip\|libxml2\|libicu\|libcrypto'; then
            fail "$(basename "$f") needs neither libzip nor libxml2" "$(readelf -d "$f" | grep NEEDED)"
        else
            pass "$(basename "$f") needs neither libzip nor libxml2"
        fi
    done
fi

# peak RSS of the CSV-only run (the target is 25 MiB; the renderer alone is ~80).
# Under AddressSanitizer (make asan: the program needs libasan) the runtime's
# own floor is ~24 MiB (`--version`: 24.6 MiB, measured), so there the budget
# is that floor, measured on the same binary, plus 6 MiB (the CSV run adds
# 1.2 MiB to --version in a plain build, 3.7 MiB under ASan).
if [ -x /usr/bin/time ]; then
    /usr/bin/time -f '%M' -o "$TMP/rss" "$LEV" run scenes/hover.yaml --set duration=0.1 \
        --csv /dev/null --quiet 2>/dev/null
    kib=$(tail -n 1 "$TMP/rss")
    if readelf -d "$LEV" 2>/dev/null | grep NEEDED | grep -q 'libasan'; then
        /usr/bin/time -f '%M' -o "$TMP/rss0" "$LEV" --version >/dev/null 2>&1
        floor=$(tail -n 1 "$TMP/rss0")
        budget=$(( ${floor:-999999} + 6144 ))
        [ "${kib:-999999}" -le "$budget" ] &&
            pass "CSV-only run (ASan): peak RSS $kib KiB <= --version's $floor KiB + 6 MiB" ||
            fail "CSV-only run (ASan): peak RSS ${kib:-?} KiB <= --version's ${floor:-?} KiB + 6 MiB"
    else
        [ "${kib:-999999}" -le 25600 ] && pass "CSV-only run: peak RSS $kib KiB <= 25 MiB" ||
            fail "CSV-only run: peak RSS ${kib:-?} KiB <= 25 MiB"
    fi
fi
