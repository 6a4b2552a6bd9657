#!/bin/sh
# The HTML report's build time and size, for synthetic sweeps of
# 100 and 10 000 cases (tests/report/make_fixture.py; 20 cases with run.csv and
# events.csv), medians of 3 builds of `levitator report DIR` (which also
# writes one detail.js per case); then the time the 10 000-case page takes to
# open in headless Chromium (until its script has drawn the plots and the
# first page of rows), when Chromium runs.  Prints markdown rows for
# bench/run.sh's table.  Usage: bench/bench_report.sh BUILD_DIR
set -eu
build=${1:-build}
LEV=$build/levitator
PY=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
now_ms() { echo $(($(date +%s%N) / 1000000)); }
median3() { printf '%s\n' "$@" | sort -n | sed -n 2p; }
for n in 100 10000; do
    $PY tests/report/make_fixture.py "$tmp/s$n" $n --files 20 >/dev/null
    t=""
    for i in 1 2 3; do
        a=$(now_ms); "$LEV" report "$tmp/s$n" >/dev/null; b=$(now_ms)
        t="$t $((b - a))"
    done
    ms=$(median3 $t)
    mb=$(awk -v b="$(wc -c <"$tmp/s$n/report.html")" 'BEGIN { printf "%.2f", b / 1e6 }')
    label=$(echo $n | sed 's/10000/10 000/')
    printf '| %-46s | %9s ms | %7s MB |\n' "report build, $label cases" "$ms" "$mb"
done
open=$($PY tests/report/check_report.py "$tmp/s10000/report.html" --time-only 2>&1 | sed -n 's/^report: opened in \([0-9]*\) ms.*/\1/p')
if [ -n "$open" ]; then
    printf '| %-46s | %9s ms | %10s |\n' "report open in Chromium, 10 000 cases" "$open" ""
else
    printf '| %-46s | %12s | %10s |\n' "report open in Chromium, 10 000 cases" "skipped" "no chromium"
fi
