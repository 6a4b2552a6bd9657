#!/bin/sh
# Sweep benchmark (rows of bench/run.sh's table): a sweep of 100 cases of 10 s
# (wall_contact.yaml, seeds 1..100, summary only) in the local pool with
# --jobs 2, against the same 100 runs as separate processes in a row
# (levitator run --summary), and the sweep's cases per second per core.
# Usage: sh bench/bench_sweep.sh LEVITATOR_BINARY
set -eu
lev=$1
dir=$(mktemp -d /tmp/levitator-bench-sweep-XXXXXX)
trap 'rm -rf "$dir"' EXIT
scene=$(pwd)/scenes/wall_contact.yaml
cat >"$dir/sweep.yaml" <<YAML
scene: $scene
set: {duration: 10}
seeds: {from: 1, count: 100}
YAML
now() { date +%s.%N; }
t0=$(now)
"$lev" sweep "$dir/sweep.yaml" --out "$dir/out" --jobs 2 --quiet
t1=$(now)
k=1
while [ "$k" -le 100 ]; do
    "$lev" run "$scene" --set duration=10 --set seed="$k" --summary "$dir/run_$k.json" --quiet
    k=$((k + 1))
done
t2=$(now)
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN {
    sw = b - a; runs = c - b
    printf "| %-46s | %12s | %10s |\n", "sweep: 100 cases of 10 s, summary only", "s", "ratio/rate"
    printf "| %-46s | %12.2f | %10s |\n", "levitator sweep --jobs 2", sw, ""
    printf "| %-46s | %12.2f | %9.2fx |\n", "100 x levitator run, one after the other", runs, runs / sw
    printf "| %-46s | %12.1f | %10s |\n", "sweep cases per second per core (2 jobs)", 100 / sw / 2, "cases/s"
}'
