#!/bin/sh
# make bench: one markdown table of medians (each bench_* binary prints its rows;
# a row whose value column names a unit heads the rows below it).
# Usage: bench/run.sh BUILD_DIR
set -eu
build=${1:-build}
echo "levitator benchmark: $(nproc) cores, $(date -u +%Y-%m-%d), medians (the machine may be shared: compare ratios within one run)"
echo
printf '| %-46s | %12s | %10s |\n' "benchmark" "value" "ratio/rate"
printf '|%s|%s|%s|\n' "------------------------------------------------" "--------------:" "-----------:"
"$build/bench_physics" scenes/wall_contact.yaml 5
"$build/bench_analysis" scenes/paper_pulse.yaml 21
"$build/bench_yaml" scenes/default.yaml 5
"$build/bench_render" "$build/levitator"
"$build/bench_rss" "$build/levitator"
sh bench/bench_sweep.sh "$build/levitator"
"$build/bench_startup" "$build/levitator" "$build/bench_startup_min" 21
"$build/bench_controllers" "$build" 5
LEVITATOR_LIB="$(cd "$build" && pwd)/liblevitator.so" PYTHONPATH=python /usr/bin/python3 bench/bench_python.py 5 ||
    echo "bench: the Python vector rows failed" >&2
sh bench/bench_report.sh "$build"
sh bench/bench_fit.sh "$build/levitator"
