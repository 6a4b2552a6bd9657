# The Python bindings (python/levitator, ctypes over BUILD/liblevitator.so):
# each unittest case of tests/python/test_levitator.py is one PASS/FAIL line.
. tests/cli/lib.sh
B=$(dirname "$LEV")
if [ -n "${ASAN_OPTIONS:-}" ]; then
    # an ASan-built liblevitator.so cannot be loaded into an uninstrumented python3
    echo "skip: python bindings under ASan"; exit 0
fi
if [ ! -f "$B/liblevitator.so" ]; then fail python_library "$B/liblevitator.so missing: run make"; exit 0; fi
LEVITATOR_LIB=$(cd "$B" && pwd)/liblevitator.so LEV="$LEV" PYTHONPATH=python \
    timeout 300 /usr/bin/python3 tests/python/test_levitator.py >"$TMP/log" 2>&1
rc=$?
sed -n 's/^\(test_[a-z_]*\) .* \.\.\. ok$/PASS: python_\1/p' "$TMP/log"
grep -E '^test_[a-z_]* .* \.\.\. (FAIL|ERROR)' "$TMP/log" | sed 's/^\(test_[a-z_]*\) .*/FAIL: python_\1/'
if [ "$rc" -ne 0 ]; then fail python_suite "exit $rc" "$(tail -n 30 "$TMP/log")"; fi
# the package imports without LEVITATOR_LIB: build/liblevitator.so found beside it
if PYTHONPATH=python /usr/bin/python3 -c 'import levitator, sys; sys.exit(0 if levitator.library_path().endswith("build/liblevitator.so") else 1)' 2>"$TMP/err"; then
    pass python_finds_tree_library; else fail python_finds_tree_library "$(cat "$TMP/err")"; fi
# the examples: a Python PID holds 0.4 m within 5 mm; the motor identified
# from a step within 1 % of K = k / (R b + k^2) and tau (needs numpy)
expect_exit python_example_pid 0 timeout 120 /usr/bin/python3 examples/python/pid.py 0.4
if /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
    expect_exit python_example_identify_motor 0 timeout 120 /usr/bin/python3 examples/python/identify_motor.py
    expect_grep python_example_identify_prints 'DC gain K = 152.1' "$TMP/out"
else
    echo "skip: python_example_identify_motor (no numpy)"
fi
