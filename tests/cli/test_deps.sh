#!/bin/sh
# Header dependencies (Makefile, DEPFLAGS = -MMD -MP): after a build, an edit
# of a header rebuilds exactly the sources that include it, directly or
# through another header, and nothing else. `make -n -W HEADER` (make as if
# HEADER had just changed; nothing is touched or run) lists the compiles; the
# includers are found independently with grep. The build must be up to date
# (make all), which `make test` guarantees.
. "$(dirname "$0")/lib.sh"
build=${1:-build}
targets="$build/levitator $build/liblevitator.a $build/liblevitator.so $build/levitator-render.so"
# a make of its own: not the jobserver or the variables of a make that runs the tests
MAKE="env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL -u MAKEOVERRIDES ${MAKE:-make}"

# the compiles make -n lists for these targets: "src/x/y.c" one a line
compiles() {
    $MAKE -n BUILD="$build" "$@" $targets 2>"$TMP/make_err" \
        | grep -o ' -c src/[^ ]*\.c' | sed 's/^ -c //' | sort -u
}

compiles >"$TMP/none"
if [ -s "$TMP/none" ] || [ -s "$TMP/make_err" ]; then
    fail "the build is up to date" "make -n would compile: $(head -n 5 "$TMP/none" | tr '\n' ' ')" \
        "$(head -c 300 "$TMP/make_err")"
    exit 0
fi
pass "the build is up to date (make -n compiles nothing)"

# includers HEADER: the .c files of src/ that include HEADER, directly or
# through headers that include it (transitive closure over #include "...")
includers() {
    echo "$1" >"$TMP/set"
    while :; do
        # the names the set is included by: src/a/b.h -> a/b.h, include/levitator/c.h -> levitator/c.h
        sed 's|^src/||; s|^include/||; s|.*|#include "&"|' "$TMP/set" >"$TMP/pat"
        { cat "$TMP/set"; grep -lF -f "$TMP/pat" include/levitator/*.h src/*/*.h src/*/*/*.h \
              src/render/render_api.def 2>/dev/null; } | sort -u >"$TMP/set2"
        cmp -s "$TMP/set" "$TMP/set2" && break
        mv "$TMP/set2" "$TMP/set"
    done
    sed 's|^src/||; s|^include/||; s|.*|#include "&"|' "$TMP/set" >"$TMP/pat"
    grep -lF -f "$TMP/pat" src/*/*.c src/*/*/*.c | sort -u
}

n_all=$(ls src/*/*.c src/*/*/*.c | wc -l)
for h in src/util/util_clock.h src/scene/scene_internal.h include/levitator/session.h \
         src/render/render_internal.h; do
    [ -f "$h" ] || continue
    includers "$h" >"$TMP/want"
    compiles -W "$h" >"$TMP/got"
    n=$(wc -l <"$TMP/got")
    if cmp -s "$TMP/want" "$TMP/got" && [ "$n" -gt 0 ] && [ "$n" -lt "$n_all" ]; then
        pass "touching $h rebuilds its $n includers only (of $n_all sources)"
    else
        fail "touching $h rebuilds its includers only" \
            "rebuilt but not an includer: $(comm -13 "$TMP/want" "$TMP/got" | tr '\n' ' ')" \
            "an includer not rebuilt: $(comm -23 "$TMP/want" "$TMP/got" | tr '\n' ' ')"
    fi
done

# a test program follows its own headers too (tests/video_check.h: the render
# tests' MP4 decoder, included by no library source)
a=$build/tests/render/test_video; b=$build/tests/util/test_csvread
if [ -x "$a" ] && [ -x "$b" ] && [ -f tests/video_check.h ] &&
   $MAKE -n BUILD="$build" "$a" "$b" 2>/dev/null | grep -q ' tests/[^ ]*\.c'; then
    echo "skipped: $a or $b is not up to date (make them first)"
elif [ -x "$a" ] && [ -x "$b" ] && [ -f tests/video_check.h ]; then
    $MAKE -n BUILD="$build" -W tests/video_check.h "$a" "$b" 2>/dev/null >"$TMP/t"
    if grep -q ' tests/render/test_video\.c' "$TMP/t" && ! grep -q 'tests/util/test_csvread\.c' "$TMP/t"; then
        pass "a test program is rebuilt for its own headers only"
    else
        fail "a test program is rebuilt for its own headers only" "$(grep -o ' tests/[^ ]*\.c' "$TMP/t" | tr '\n' ' ')"
    fi
fi
