#!/bin/sh
# Run every test: the cmocka suites in BUILD/tests, the CLI scripts in
# tests/cli, tests/batch and tests/report. Prints one closing line "tests: N passed, N failed".
# Usage: tests/run.sh BUILD_DIR [FILTER]
set -u
build=${1:-build}
filter=${2:-}
pass=0; fail=0; failed=""
log=$(mktemp); trap 'rm -f "$log"' EXIT
for t in "$build"/tests/*/test_*; do
    [ -x "$t" ] || continue
    case "$t" in *"$filter"*) ;; *) continue ;; esac
    name=$(basename "$t")
    LEV="$build/levitator" CMOCKA_MESSAGE_OUTPUT=stdout "$t" >"$log" 2>&1; rc=$?
    p=$(grep -o '\[  PASSED  \] [0-9]* test' "$log" | tail -n 1 | tr -dc 0-9)
    f=$(grep -o '\[  FAILED  \] [0-9]* test' "$log" | tail -n 1 | tr -dc 0-9)
    p=${p:-0}; f=${f:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi   # crashed before its summary
    pass=$((pass + p)); fail=$((fail + f))
    echo "$name: $p passed, $f failed"
    if [ "$f" -ne 0 ]; then failed="$failed $name"; sed 's/^/    /' "$log" | grep -v '^    \[ *\(RUN\|OK\) *\]' | head -n 60; fi
done
# the shell suites: PASS:/FAIL: lines, the build folder as their argument
# (tests/batch: levitator sweep through GNU Parallel and a local Slurm)
for t in tests/cli/test_*.sh tests/report/test_*.sh tests/batch/test_*.sh; do
    [ -f "$t" ] || continue
    case "$t" in *"$filter"*) ;; *) continue ;; esac
    name=$(basename "$t" .sh)
    LEV="$build/levitator" sh "$t" "$build" >"$log" 2>&1; rc=$?
    p=$(grep -c '^PASS: ' "$log"); f=$(grep -c '^FAIL: ' "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    pass=$((pass + p)); fail=$((fail + f))
    echo "$name: $p passed, $f failed$(grep -m1 'skipped:' "$log" | sed 's/^/ (/; s/$/)/')"
    if [ "$f" -ne 0 ]; then failed="$failed $name"; grep -v '^PASS: ' "$log" | sed 's/^/    /' | head -n 60; fi
done
[ -n "$failed" ] && echo "failing:$failed"
echo "tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
