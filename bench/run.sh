#!/bin/sh
# make bench: one table of medians. Usage: bench/run.sh BUILD_DIR
set -eu
build=${1:-build}
echo "levitator benchmark ($(nproc) cores; $(date -u +%Y-%m-%d))"
"$build/bench_physics" scenes/wall_contact.yaml 5
"$build/bench_analysis" scenes/paper_pulse.yaml 21
"$build/bench_render" "$build/levitator"
