# make install: into a temporary DESTDIR, then the staged tree is moved to its
# PREFIX (what a package does) and used from another folder: the program on an
# installed scene, the rendering module, the man page, pkg-config and both
# libraries (a program linked against liblevitator.so and one against
# liblevitator.a, each run), and a second install to another PREFIX.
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
so_real=liblevitator.so.$(sed -n 's/^#define LEV_VERSION "\(.*\)"/\1/p' "$src/include/levitator/version.h")
so_name=liblevitator.so.$(echo "${so_real#liblevitator.so.}" | cut -d. -f1)
for f in bin/levitator lib/liblevitator.a lib/pkgconfig/levitator.pc lib/$so_real lib/levitator/levitator-render.so \
         lib/levitator/levitator-fmi2.so lib/levitator/levitator-fmi3.so lib/levitator/levitator-pack.so \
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
[ -L "$s/lib/$so_name" ] && [ "$(readlink "$s/lib/$so_name")" = "$so_real" ] &&
    [ -L "$s/lib/liblevitator.so" ] && [ "$(readlink "$s/lib/liblevitator.so")" = "$so_name" ] &&
    pass "liblevitator.so -> $so_name -> $so_real" || fail "shared library links" "$(ls -l "$s/lib")"
readelf -d "$s/lib/$so_real" | grep SONAME | grep -qF "[$so_name]" && pass "soname $so_name" ||
    fail "soname $so_name" "$(readelf -d "$s/lib/$so_real" | grep SONAME)"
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

# the rendering module, found in PREFIX/lib/levitator by the installed program
"$prefix/bin/levitator" run "$prefix/share/levitator/scenes/hover.yaml" --set duration=0.2 \
    --set render.width=160 --set render.height=120 --snapshot 0.1=snap.png --quiet 2>"$TMP/err" &&
    [ -s snap.png ] && pass "installed program draws a snapshot (installed module)" ||
    fail "installed program draws a snapshot (installed module)" "$(cat "$TMP/err")"
mv "$prefix/lib/levitator/levitator-render.so" "$TMP/module.so"
"$prefix/bin/levitator" run "$prefix/share/levitator/scenes/hover.yaml" --set duration=0.2 \
    --csv nomod.csv --snapshot 0.1=nomod.png --quiet 2>"$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q 'levitator-render.so' "$TMP/err" && grep -qF "$prefix/lib/levitator/levitator-render.so" "$TMP/err" &&
    [ ! -e nomod.png ] && [ ! -e nomod.csv ] &&
    pass "module missing: exit 1 naming the paths tried, nothing written" ||
    fail "module missing: exit 1 naming the paths tried, nothing written" "exit $rc" "$(cat "$TMP/err")"
"$prefix/bin/levitator" run "$prefix/share/levitator/scenes/hover.yaml" --set duration=0.2 \
    --csv nomod.csv --quiet 2>"$TMP/err" && [ -s nomod.csv ] &&
    pass "module missing: a CSV run still works" || fail "module missing: a CSV run still works" "$(cat "$TMP/err")"
printf 'const int *levr_module(void);\nconst int *levr_module(void) { static const int abi = 999; return &abi; }\n' >fake.c
cc -shared -fPIC -o "$prefix/lib/levitator/levitator-render.so" fake.c
"$prefix/bin/levitator" run "$prefix/share/levitator/scenes/hover.yaml" --set duration=0.2 \
    --snapshot 0.1=fake.png --quiet 2>"$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q 'another build' "$TMP/err" && pass "a module of another build is refused (exit 1)" ||
    fail "a module of another build is refused (exit 1)" "exit $rc" "$(cat "$TMP/err")"
mv "$TMP/module.so" "$prefix/lib/levitator/levitator-render.so"

# levitator fmu from the installed tree: the installed FMI binaries and packer
# (PREFIX/lib/levitator), not the source tree's; the FMU unzips with its
# binary (byte for byte the installed one), the scene and modelDescription.xml
for v in 2 3; do
    [ "$v" = 2 ] && bindir=binaries/linux64 || bindir=binaries/x86_64-linux
    if timeout 120 "$prefix/bin/levitator" fmu "$prefix/share/levitator/scenes/default.yaml" --fmi $v \
        -o x$v.fmu >"$TMP/out" 2>"$TMP/err" &&
        /usr/bin/python3 - x$v.fmu "$bindir" "$prefix/lib/levitator/levitator-fmi$v.so" "$v.0" >"$TMP/py" 2>&1 <<'PY'
import sys, zipfile, xml.etree.ElementTree as ET
fmu, bindir, binary, version = sys.argv[1:5]
z = zipfile.ZipFile(fmu)
assert z.testzip() is None
names = z.namelist()
for n in ("modelDescription.xml", bindir + "/levitator.so", "resources/default.yaml",
          "resources/levitator-fmu.txt"):
    assert n in names, (n, names)
assert z.read(bindir + "/levitator.so") == open(binary, "rb").read(), "not the installed binary"
root = ET.fromstring(z.read("modelDescription.xml"))
assert root.tag == "fmiModelDescription" and root.get("fmiVersion") == version, root.attrib
assert root.find("CoSimulation").get("modelIdentifier") == "levitator"
assert any(v.get("name") == "y" for v in root.iter() if v.get("causality") == "output")
PY
    then pass "installed levitator fmu --fmi $v: the FMU unzips with the installed binary and modelDescription.xml"
    else fail "installed levitator fmu --fmi $v: the FMU unzips with the installed binary and modelDescription.xml" \
        "$(cat "$TMP/err" "$TMP/py" 2>/dev/null | tail -n 5)"; fi
done
# the packer missing: exit 1 naming it and the paths tried; an existing FMU is left as it was
mv "$prefix/lib/levitator/levitator-pack.so" "$TMP/pack.so"
printf 'old\n' >keep.fmu
"$prefix/bin/levitator" fmu "$prefix/share/levitator/scenes/default.yaml" -o keep.fmu 2>"$TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q 'levitator-pack.so' "$TMP/err" && grep -qF "$prefix/lib/levitator/levitator-pack.so" "$TMP/err" &&
    [ "$(cat keep.fmu)" = old ] && [ -z "$(ls -A . | grep -v '^keep.fmu$' | grep 'keep')" ] &&
    pass "packer missing: levitator fmu exits 1 naming the paths tried, the old FMU untouched" ||
    fail "packer missing: levitator fmu exits 1 naming the paths tried, the old FMU untouched" "exit $rc" "$(cat "$TMP/err")"
mv "$TMP/pack.so" "$prefix/lib/levitator/levitator-pack.so"

# the Python package, where Debian's python3 looks for PREFIX (here on
# PYTHONPATH, the PREFIX being a temporary folder), loading the installed
# library beside it (PREFIX/lib), not the source tree's
pyver=$(/usr/bin/python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])')
if env -u LEVITATOR_LIB PYTHONPATH="$prefix/lib/python$pyver/dist-packages" /usr/bin/python3 -c '
import levitator, sys
lib = levitator.library_path()
assert lib.startswith(sys.argv[1]), lib
sim = levitator.Simulation(sys.argv[1] + "/share/levitator/scenes/hover.yaml", set={"duration": 0.01})
sim.reset()
o = [sim.step(3.2) for _ in range(10)][-1]
assert abs(o.t - 0.01) < 1e-12 and o.v == 3.2, o
' "$prefix" >"$TMP/out" 2>&1; then pass "installed Python package steps with the installed library"
else fail "installed Python package steps with the installed library" "$(cat "$TMP/out")"; fi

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

# pkg-config and the libraries
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
if flags=$(pkg-config --cflags --libs levitator 2>"$TMP/err"); then
    pass "pkg-config --cflags --libs levitator"
else
    fail "pkg-config --cflags --libs levitator" "$(cat "$TMP/err")"
fi
[ "$(pkg-config --variable=prefix levitator)" = "$prefix" ] && pass "levitator.pc names the PREFIX" ||
    fail "levitator.pc names the PREFIX" "$(pkg-config --variable=prefix levitator)"
[ "$(pkg-config --modversion levitator)" = "$(sed -n 's/^#define LEV_VERSION "\(.*\)"/\1/p' "$src/include/levitator/version.h")" ] &&
    pass "pkg-config version is the program's" || fail "pkg-config version"
cat >hover.c <<'C'
/* hover speed of the default model against omega* = sqrt(g m / C), and one
 * frame drawn: the renderer comes from levitator-render.so (shared library) or
 * from the archive itself (static) */
#include <levitator/draw.h>
#include <levitator/model.h>
#include <levitator/render.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
int main(void)
{
    LevModel m;
    lev_model_default(&m);
    LevEquilibrium e = lev_equilibrium(&m.p);
    double want = m.p.g * m.p.m / m.p.C;   /* omega*^2 (no libm of our own: nothing but pkg-config links) */
    printf("%.6f %.6f\n", e.omega * e.omega, want);
    int bad = fabs(e.omega * e.omega - want) < 1e-9 * want ? 0 : 1;

    char err[4096];
    LevRenderSpec spec = m.render;
    spec.width = 64;
    spec.height = 48;
    spec.msaa = 0;
    LevrRenderer *r = levr_create(&spec, err, sizeof err);
    if (!r) {
        fprintf(stderr, "levr_create: %s\n", err);
        return 2;
    }
    LevSample s;
    memset(&s, 0, sizeof s);
    s.y = 0.2;
    s.pos[1] = 0.2 + m.p.radius;
    s.quat[0] = 1;
    s.setpoint = NAN;
    LevrFrame *f = calloc(1, sizeof *f);
    levr_frame_fill(&m, &s, f);
    int w = 0, h = 0;
    const uint8_t *px = levr_draw(r, f) == 0 ? levr_pixels(r, &w, &h) : NULL;
    long lit = 0;
    for (int k = 0; px && k < w * h; k++)
        lit += px[4 * k] || px[4 * k + 1] || px[4 * k + 2];
    printf("frame %dx%d, %ld lit pixels, %s\n", w, h, lit, levr_gl_backend(r));
    levr_destroy(r);
    free(f);
    lev_model_free(&m);
    return bad || w != 64 || h != 48 || lit == 0 ? 1 : 0;
}
C
sed -i 's/#include <string.h>/#include <stdlib.h>\n#include <string.h>/' hover.c
# shared: nothing but pkg-config's output on the command line
if cc -std=c11 -Wall -Werror -o hover hover.c $flags 2>"$TMP/err"; then
    pass "shared: cc hover.c \$(pkg-config --cflags --libs levitator) links"
    readelf -d hover | grep NEEDED | grep -qF "[$so_name]" && pass "shared: the program needs $so_name" ||
        fail "shared: the program needs $so_name" "$(readelf -d hover | grep NEEDED)"
    LD_LIBRARY_PATH="$prefix/lib" ./hover >"$TMP/out" 2>&1 &&
        pass "shared: it runs: hover omega = sqrt(g m / C), a frame drawn through the installed module" ||
        fail "shared: it runs" "$(cat "$TMP/out")"
else
    fail "shared: cc hover.c \$(pkg-config --cflags --libs levitator) links" "$(cat "$TMP/err")"
fi
# static: the archive, asked for with -Wl,-Bstatic; everything else from
# pkg-config --static (its dependencies stay shared: -Wl,-Bdynamic in Libs.private)
sflags=$(pkg-config --static --libs levitator)
if cc -std=c11 -Wall -Werror -o hover-static hover.c $(pkg-config --cflags levitator) -Wl,-Bstatic $sflags 2>"$TMP/err"; then
    pass "static: cc hover.c -Wl,-Bstatic \$(pkg-config --static --libs levitator) links"
    readelf -d hover-static | grep NEEDED | grep -q liblevitator &&
        fail "static: the program needs no liblevitator.so" "$(readelf -d hover-static | grep NEEDED)" ||
        pass "static: the program needs no liblevitator.so"
    env -u LD_LIBRARY_PATH ./hover-static >"$TMP/out" 2>&1 && pass "static: it runs (hover omega, a frame drawn)" ||
        fail "static: it runs" "$(cat "$TMP/out")"
else
    fail "static: cc hover.c -Wl,-Bstatic \$(pkg-config --static --libs levitator) links" "$(cat "$TMP/err")"
fi

# a second install, same build folder, another PREFIX: the .pc and the
# program's compiled-in folders follow it
prefix2="$TMP/prefix2"
if env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -j2 -C "$src" install BUILD="$build" PREFIX="$prefix2" DESTDIR="$TMP/stage2" >"$TMP/log" 2>&1; then
    pc2="$TMP/stage2$prefix2/lib/pkgconfig/levitator.pc"
    grep -qx "prefix=$prefix2" "$pc2" && pass "install PREFIX=B after PREFIX=A: levitator.pc names B" ||
        fail "install PREFIX=B after PREFIX=A: levitator.pc names B" "$(head -n 2 "$pc2")"
    strings "$TMP/stage2$prefix2/bin/levitator" | grep -qF "$prefix2/share/levitator" &&
        ! strings "$TMP/stage2$prefix2/bin/levitator" | grep -qF "$prefix/share/levitator" &&
        pass "install PREFIX=B after PREFIX=A: the program's data folder is B's" ||
        fail "install PREFIX=B after PREFIX=A: the program's data folder is B's"
else
    fail "make install PREFIX=B" "$(tail -n 20 "$TMP/log")"
fi

# make uninstall removes what install put in PREFIX/lib/levitator (and the folder)
if env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -C "$src" uninstall BUILD="$build" PREFIX="$prefix2" DESTDIR="$TMP/stage2" >"$TMP/log" 2>&1; then
    left=""
    for f in bin/levitator lib/levitator/levitator-render.so lib/levitator/levitator-fmi2.so \
             lib/levitator/levitator-fmi3.so lib/levitator/levitator-pack.so lib/levitator lib/$so_real; do
        [ -e "$TMP/stage2$prefix2/$f" ] && left="$left $f"
    done
    [ -z "$left" ] && pass "make uninstall removes the program, the modules and the FMI binaries" ||
        fail "make uninstall removes the program, the modules and the FMI binaries" "left:$left"
else
    fail "make uninstall" "$(tail -n 20 "$TMP/log")"
fi
