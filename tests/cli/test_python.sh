# The Python bindings (python/levitator, ctypes over BUILD/liblevitator.so):
# each unittest case of tests/python/test_levitator.py, test_parity.py (on par
# with the CLI; misuse, threads) and test_gym.py (levitator.gym) is one PASS/FAIL line.
. tests/cli/lib.sh
B=$(dirname "$LEV")
if [ ! -f "$B/liblevitator.so" ]; then fail python_library "$B/liblevitator.so missing: run make"; exit 0; fi
if [ -n "${ASAN_OPTIONS:-}" ]; then
    # make asan: an ASan-built liblevitator.so loads into the uninstrumented
    # python3 with the ASan runtime preloaded; the interpreter's own
    # allocations are not ours to judge (no leak check), the library's
    # memory errors still stop the run (exit 86).  The misuse suite
    # (use after close, threads, NUL) and the parity suite run there.
    ASAN_RT=$(${CC:-cc} -print-file-name=libasan.so)
    run_py() {
        LD_PRELOAD="$ASAN_RT" ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" \
        LEVITATOR_LIB=$(cd "$B" && pwd)/liblevitator.so LEV="$LEV" PYTHONPATH=python \
            timeout 1200 /usr/bin/python3 "$@"
    }
    SUITES="tests/python/test_parity.py"
else
    run_py() {
        LEVITATOR_LIB=$(cd "$B" && pwd)/liblevitator.so LEV="$LEV" PYTHONPATH=python \
            timeout 600 /usr/bin/python3 "$@"
    }
    SUITES="tests/python/test_levitator.py tests/python/test_parity.py tests/python/test_gym.py"
fi
for suite in $SUITES; do
    name=$(basename "$suite" .py)
    run_py "$suite" >"$TMP/log" 2>&1
    rc=$?
    sed -n 's/^\(test_[a-z_]*\) .* \.\.\. ok$/PASS: python_\1/p' "$TMP/log"
    grep -E '^test_[a-z_]* .* \.\.\. (FAIL|ERROR)' "$TMP/log" | sed 's/^\(test_[a-z_]*\) .*/FAIL: python_\1/'
    if [ "$rc" -ne 0 ]; then fail "python_suite_$name" "exit $rc" "$(tail -n 30 "$TMP/log")"; fi
done
[ -n "${ASAN_OPTIONS:-}" ] && exit 0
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
# the RL example: a PD policy over HoverVecEnv holds 16 set-points within 1 mm (no Gymnasium)
expect_exit python_example_rl_hover 0 timeout 120 env PYTHONPATH=python /usr/bin/python3 examples/python/rl_hover.py
expect_grep python_example_rl_hover_prints 'PD: largest |y - setpoint|' "$TMP/out"
