# make install: into a temporary DESTDIR, then the staged tree is moved to its
# PREFIX (what a package does) and used from another folder: the program on an
# installed scene, the man page, pkg-config and the library.
. tests/cli/lib.sh

src=$(pwd)
prefix="$TMP/prefix"
stage="$TMP/stage"
build="$TMP/build"          # out of the source tree's build/, so tests do not race
if env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -j2 -C "$src" install BUILD="$build" PREFIX="$prefix" DESTDIR="$stage" >"$TMP/log" 2>&1; then
    pass "make install PREFIX DESTDIR"
else
    fail "make install PREFIX DESTDIR" "$(tail -n 20 "$TMP/log")"; exit 0
fi
[ ! -e "$prefix" ] && pass "DESTDIR install writes nothing under PREFIX itself" || fail "DESTDIR respected"

s="$stage$prefix"
missing=""
for f in bin/levitator lib/liblevitator.a lib/pkgconfig/levitator.pc \
         include/levitator/model.h include/levitator/scene.h include/levitator/sim.h \
         include/levitator/analysis.h include/levitator/draw.h include/levitator/version.h \
         share/man/man1/levitator.1 share/levitator/scenes/default.yaml \
         share/levitator/scenes/csv_input.yaml share/levitator/data/input_example.csv; do
    [ -f "$s/$f" ] || missing="$missing $f"
done
[ -d "$s/share/levitator/shaders" ] || missing="$missing share/levitator/shaders/"
[ -z "$missing" ] && pass "installed files exist" || fail "installed files exist" "missing:$missing"
n_scenes=$(ls "$src"/scenes/*.yaml | wc -l)
[ "$(ls "$s"/share/levitator/scenes/*.yaml | wc -l)" -eq "$n_scenes" ] && pass "every scene installed" ||
    fail "every scene installed"
[ -x "$s/bin/levitator" ] && pass "program is executable" || fail "program is executable"
if [ -d "$src/shaders" ]; then
    [ "$(ls "$src/shaders" | wc -l)" -eq "$(ls "$s/share/levitator/shaders" | wc -l)" ] &&
        pass "shaders installed" || fail "shaders installed"
fi

# deploy the staged tree and use it from elsewhere
mkdir -p "$(dirname "$prefix")" && mv "$s" "$prefix"
mkdir -p "$TMP/elsewhere"
cd "$TMP/elsewhere"
"$prefix/bin/levitator" --version >"$TMP/out" 2>&1 && grep -q '^levitator [0-9]' "$TMP/out" &&
    pass "installed --version" || fail "installed --version" "$(cat "$TMP/out")"
"$prefix/bin/levitator" run "$prefix/share/levitator/scenes/freefall.yaml" --csv fall.csv -q 2>"$TMP/err" &&
    head -n 1 fall.csv | grep -q '^t,v,i_a,omega,y,vy' && pass "installed program runs an installed scene" ||
    fail "installed program runs an installed scene" "$(cat "$TMP/err")"
"$prefix/bin/levitator" run "$prefix/share/levitator/scenes/csv_input.yaml" --set duration=1 --csv in.csv -q \
    2>"$TMP/err" && pass "installed csv_input scene finds the installed data" ||
    fail "installed csv_input scene finds the installed data" "$(cat "$TMP/err")"

"$prefix/bin/levitator" identify --json >"$TMP/out" 2>"$TMP/err" && grep -q '{' "$TMP/out" &&
    pass "installed identify finds the installed paper tables" ||
    fail "installed identify finds the installed paper tables" "$(cat "$TMP/err")"

# man page: renders without warnings, and names every subcommand and option
man1="$prefix/share/man/man1/levitator.1"
if command -v groff >/dev/null 2>&1; then
    groff -man -Tutf8 -ww -z "$man1" >"$TMP/groff" 2>&1
    [ ! -s "$TMP/groff" ] && pass "man page renders without warnings" ||
        fail "man page renders without warnings" "$(head -n 10 "$TMP/groff")"
    groff -man -Tutf8 "$man1" 2>/dev/null | sed 's/.\x08//g' >"$TMP/man.txt"
elif command -v man >/dev/null 2>&1; then
    MANWIDTH=80 man -l "$man1" 2>"$TMP/groff" | sed 's/.\x08//g' >"$TMP/man.txt"
    [ ! -s "$TMP/groff" ] && pass "man page renders without warnings" || fail "man page renders" "$(cat "$TMP/groff")"
fi
if [ -s "$TMP/man.txt" ]; then
    tr -d ' \n' <"$TMP/man.txt" >"$TMP/man.flat"   # the page wraps long keys
    miss=""
    for w in "levitator run" "levitator analyze" "levitator identify" --csv --events --video --frames \
             --snapshot --set --quiet --json --paper --help --version "t,v,i_a,omega,y,vy" \
             "equilibrium.{omega,i_a,v}" "tf.{num,den}" "margins.{gain,gain_crossover,phase_deg,phase_crossover}" \
             "rank.{controllability,observability,output_controllability}" "EXIT STATUS"; do
        grep -qF -- "$(printf '%s' "$w" | tr -d ' ')" "$TMP/man.flat" || miss="$miss $w"
    done
    # every option that the program's own help lists is in the man page
    for o in $("$prefix/bin/levitator" --help | grep -o -- '--[a-z]*' | sort -u) \
             $("$prefix/bin/levitator" run --help | grep -o -- '--[a-z]*' | sort -u); do
        grep -qF -- "$o" "$TMP/man.flat" || miss="$miss $o"
    done
    [ -z "$miss" ] && pass "man page documents every command and option" || fail "man page documents" "missing:$miss"
fi

# pkg-config and the library
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
if flags=$(pkg-config --cflags --libs levitator 2>"$TMP/err"); then
    pass "pkg-config --cflags --libs levitator"
else
    fail "pkg-config --cflags --libs levitator" "$(cat "$TMP/err")"
fi
[ "$(pkg-config --modversion levitator)" = "$(sed -n 's/^#define LEV_VERSION "\(.*\)"/\1/p' "$src/include/levitator/version.h")" ] &&
    pass "pkg-config version is the program's" || fail "pkg-config version"
cat >hover.c <<'C'
/* hover speed of the default model against omega* = sqrt(g m / C) */
#include <levitator/model.h>
#include <math.h>
#include <stdio.h>
int main(void)
{
    LevModel m;
    lev_model_default(&m);
    LevEquilibrium e = lev_equilibrium(&m.p);
    double want = sqrt(m.p.g * m.p.m / m.p.C);
    printf("%.6f %.6f\n", e.omega, want);
    lev_model_free(&m);
    return fabs(e.omega - want) < 1e-9 * want ? 0 : 1;
}
C
if cc -std=c11 -Wall -Werror -o hover hover.c $flags 2>"$TMP/err"; then
    pass "a program using lev_model_default + lev_equilibrium compiles and links"
    ./hover >"$TMP/out" 2>&1 && pass "it runs: hover omega = sqrt(g m / C)" || fail "it runs" "$(cat "$TMP/out")"
else
    fail "a program using lev_model_default + lev_equilibrium compiles and links" "$(cat "$TMP/err")"
fi
