#!/bin/sh
# Fit benchmark (rows of bench/run.sh's table): `levitator fit` of a 120 s log
# at 25 ms (4800 rows; FloatShield with fan.height_decay 5, steps of the input
# every 2 s, 0.5 mm noise and 1 mm quantization, made here by the simulator)
# with 4 free parameters (k_h, B, T, log.u_offset) from starts 30 % off, 8
# starts on --jobs 2 with --plant 1d; the fit's wall time (target: under 10 s)
# and the 3-D re-simulation of the result.
# Usage: sh bench/bench_fit.sh LEVITATOR_BINARY
set -eu
lev=$1
dir=$(mktemp -d /tmp/levitator-bench-fit-XXXXXX)
trap 'rm -rf "$dir"' EXIT
steps=$(awk 'BEGIN { srand(7); s = "[[0, 46]"; for (t = 2; t < 120; t += 2) s = s sprintf(", [%d, %.1f]", t, 45 + 4 * rand()); print s "]" }')
cat >"$dir/truth.yaml" <<YAML
preset: floatshield
duration: 120
dt: 0.001
fan: {height_decay: 5.0}
output: {csv_period: 0.025}
initial: {airspeed: 9.602}
input: {type: steps, steps: $steps}
YAML
cat >"$dir/start.yaml" <<YAML
preset: floatshield
dt: 0.001
fan: {height_decay: 6.5}
sphere: {drag_coeff: 5.3123e-4}
motor: {time_constant: 0.3426}
initial: {airspeed: 9.602}
YAML
"$lev" run "$dir/truth.yaml" --csv "$dir/truth.csv" --quiet
python3 tests/cli/fit_synth.py "$dir/truth.csv" "$dir/log" --noise 0.0005 --quant 0.001 --uunit percent --vmax 100 --seed 11
"$lev" fit "$dir/start.yaml" --log "$dir/log.yaml" \
    --fit fan.height_decay,sphere.drag_coeff,motor.time_constant,log.u_offset \
    --bounds fan.height_decay=1:20 --bounds sphere.drag_coeff=2e-4:8e-4 \
    --bounds motor.time_constant=0.1:1.5 --bounds log.u_offset=-3:3 \
    --starts 8 --jobs 2 --json "$dir/fit.json" >"$dir/out" 2>&1 || true
python3 - "$dir/fit.json" <<'P'
import json, sys
r = json.load(open(sys.argv[1]))
fit = [e for e in r["fit"]["identification"] if e["plant"] == "1d"][0]["fit_percent"]
row = "| %-46s | %12s | %10s |"
print(row % ("fit: 120 s log at 25 ms, 4 keys, 8 starts, 2 jobs", "s", "ratio/rate"))
print(row % ("levitator fit --plant 1d (target < 10 s)", "%.2f" % r["wall_time"], "%d sims" % r["evaluations"]))
print(row % ("its 3-D re-simulation (120 s)", "%.2f" % r["wall_time_3d"], "fit %.1f %%" % fit))
P
