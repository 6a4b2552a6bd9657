# `make examples` builds everything the README's "Bring your own controller"
# commands use: the C plugin, the echo controller and build/liblevitator.so,
# which examples/python/pid.py loads (after `make demo`, which builds only the
# program and the renderer, the Python example would find no library).
# `make -n -B` lists every command the target needs without running one.
. tests/cli/lib.sh
B=$(dirname "$LEV")
MAKE="env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL -u MAKEOVERRIDES ${MAKE:-make}"
if ! $MAKE -n -B BUILD="$B" examples >"$TMP/plan" 2>"$TMP/make_err"; then
    fail make_examples_plan "make -n -B examples failed:" "$(head -c 300 "$TMP/make_err")"
    exit 0
fi
for f in examples/controllers/pid_plugin.so examples/controllers/echo_controller liblevitator.so; do
    if grep -q -- "$B/$f\( \|$\)" "$TMP/plan"; then
        pass "make examples builds $B/$f"
    else
        fail "make examples builds $B/$f" "not in the commands of make -n -B examples"
    fi
done
