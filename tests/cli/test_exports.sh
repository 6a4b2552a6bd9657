#!/bin/sh
# liblevitator.so exports the public API and nothing else (docs/design.md,
# Layers and interfaces): the dynamic symbols it defines are exactly the
# functions declared in include/levitator/*.h (both ways: a public function
# not marked LEV_API is missing from the library, a private one exported is
# extra). The declarations are listed by the compiler itself (gcc -aux-info
# over every public header), the exports by nm -D. Also: the Python binding's
# symbols are exported, and levitator-render.so exports levr_module only.
. "$(dirname "$0")/lib.sh"
build=${1:-build}
so=$build/liblevitator.so
mod=$build/levitator-render.so
CC=${CC:-cc}

if [ ! -f "$so" ] || [ ! -f "$mod" ]; then
    fail "the libraries are built" "no $so or $mod (make all)"
    exit 0
fi

# declared: every function of the public headers, but lev_controller_plugin
# (controller.h: the symbol a plugin defines, not the library)
for h in include/levitator/*.h; do echo "#include \"levitator/${h##*/}\""; done >"$TMP/all.c"
if ! $CC -std=c11 -Iinclude -fsyntax-only -aux-info "$TMP/aux" "$TMP/all.c" 2>"$TMP/err"; then
    fail "the public headers compile alone" "$(head -c 600 "$TMP/err")"
    exit 0
fi
grep '^/\* include/levitator/' "$TMP/aux" | sed 's/^[^(]*\*\/ extern //; s/ (.*$//; s/^.*[ *]//' \
    | grep -v '^lev_controller_plugin$' | sort -u >"$TMP/declared"
n_decl=$(wc -l <"$TMP/declared")
if [ "$n_decl" -ge 50 ]; then pass "the headers declare $n_decl functions"
else fail "the headers declare functions" "only $n_decl found: $(head -c 300 "$TMP/declared")"; fi

# exported: every dynamic symbol the library defines (functions and data)
nm -D --defined-only "$so" | awk '$2 != "A" { sub(/@.*/, "", $3); print $3 }' | sort -u >"$TMP/exported"
n_exp=$(wc -l <"$TMP/exported")

comm -13 "$TMP/declared" "$TMP/exported" >"$TMP/extra"
comm -23 "$TMP/declared" "$TMP/exported" >"$TMP/missing"
if [ ! -s "$TMP/extra" ]; then pass "liblevitator.so exports nothing the headers do not declare ($n_exp symbols)"
else fail "liblevitator.so exports only the public API" "$(wc -l <"$TMP/extra") extra:" "$(head -n 20 "$TMP/extra" | tr '\n' ' ')"; fi
if [ ! -s "$TMP/missing" ]; then pass "liblevitator.so exports every declared function"
else fail "liblevitator.so exports every declared function" "$(wc -l <"$TMP/missing") missing (not LEV_API, or not linked in):" "$(head -n 20 "$TMP/missing" | tr '\n' ' ')"; fi

# the Python binding (ctypes) finds every symbol it calls
grep -ho 'lib\.lev[a-z_0-9]*' python/levitator/*.py | sed 's/^lib\.//' | sort -u >"$TMP/python"
comm -23 "$TMP/python" "$TMP/exported" >"$TMP/py_missing"
if [ -s "$TMP/python" ] && [ ! -s "$TMP/py_missing" ]; then pass "the Python binding's $(wc -l <"$TMP/python") symbols are exported"
else fail "the Python binding's symbols are exported" "missing: $(tr '\n' ' ' <"$TMP/py_missing")"; fi

# the render module: its entry table only
m=$(nm -D --defined-only "$mod" | awk '$2 != "A" { sub(/@.*/, "", $3); print $3 }' | tr '\n' ' ')
if [ "$m" = "levr_module " ]; then pass "levitator-render.so exports levr_module only"
else fail "levitator-render.so exports levr_module only" "exports: $(echo "$m" | head -c 400)"; fi
# the FMU packer (levitator-pack.so): its entry table only
m=$(nm -D --defined-only "$build/levitator-pack.so" | awk '$2 != "A" { sub(/@.*/, "", $3); print $3 }' | tr '\n' ' ')
if [ "$m" = "levp_module " ]; then pass "levitator-pack.so exports levp_module only"
else fail "levitator-pack.so exports levp_module only" "exports: $(echo "$m" | head -c 400)"; fi

# the program's commands are not in the library
if nm -D --defined-only "$so" | grep -q ' lev_cli_'; then fail "no lev_cli_* in liblevitator.so"
else pass "no lev_cli_* in liblevitator.so"; fi

# the module's table carries the text of src/render/render_api.def: a module
# built from another list (here: one parameter renamed in a copy) is refused
# with exit 1 and nothing written; the unchanged copy works
if [ -x "$build/levitator" ]; then
    mkdir -p "$TMP/bin"
    cp "$build/levitator" "$TMP/bin/levitator"
    cp "$mod" "$TMP/bin/levitator-render.so"
    run_snap() {
        timeout 120 "$TMP/bin/levitator" run scenes/hover.yaml --set duration=0.1 \
            --set render.width=64 --set render.height=48 --snapshot "0.05=$1" --quiet 2>"$TMP/err"
    }
    if run_snap "$TMP/ok.png" && [ -s "$TMP/ok.png" ]; then pass "a copied program uses the module beside it"
    else fail "a copied program uses the module beside it" "$(head -c 400 "$TMP/err")"; fi
    if python3 - "$TMP/bin/levitator-render.so" <<'PY'
import sys
p = sys.argv[1]
b = open(p, "rb").read()
old = b"int levr_draw(LevrRenderer *r, const LevrFrame *f);"
new = b"int levr_draw(LevrRenderer *r, const LevrFrame *g);"
if b.count(old) != 1:
    sys.exit(1)
open(p, "wb").write(b.replace(old, new))
PY
    then
        run_snap "$TMP/bad.png"; rc=$?
        if [ "$rc" -eq 1 ] && grep -q 'render functions are not this program' "$TMP/err" && [ ! -e "$TMP/bad.png" ]; then
            pass "a module of another render_api.def is refused (exit 1, nothing written)"
        else
            fail "a module of another render_api.def is refused (exit 1, nothing written)" "exit $rc" "$(head -c 400 "$TMP/err")"
        fi
    else
        fail "the module carries the text of render_api.def" "no 'int levr_draw(...)' once in $mod"
    fi
fi
