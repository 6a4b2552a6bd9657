#!/bin/sh
# Calibrate a FloatShield scene to a measured log, end to end (README,
# "Calibrate to your rig"). There is no third-party log here, so the
# "measurement" is made by the simulator with its own sensor model (0.5 mm
# noise, 1 mm steps, one 25 ms sample late: the y_measured column of an
# open-loop run) from known values; the fit starts 30 % off and should find
# them again. Writes, under OUT (default renders/fit):
#   measured.csv, measured.yaml  the log and its descriptor
#   fit.json, fit.png            the fit: values, standard errors, fit %, figure
#   calibrated.yaml              the start scene with the fitted values written in
#   replay.png, replay.json      the calibrated scene replaying the log (its
#                                fit % in the summary), the measured ball
#                                drawn as a ghost beside the simulated one
# usage: examples/fit/floatshield_demo.sh [LEVITATOR [OUT]]
set -eu
LEV=${1:-build/levitator}
OUT=${2:-renders/fit}
mkdir -p "$OUT"

# the rig as it "really" is: height decay 5 1/s and the preset's drag and lag
cat >"$OUT/truth.yaml" <<'Y'
preset: floatshield
duration: 10.0
fan: {height_decay: 5.0}
output: {csv_period: 0.025}
initial: {airspeed: 9.602}
sensor: {noise_std: 0.0005, quantization: 0.001, delay: 0.025}
input:
  type: steps
  steps: [[0, 45], [0.5, 48], [2.5, 46], [4.5, 49], [6.5, 45.5], [8.5, 47.5]]
Y
"$LEV" run "$OUT/truth.yaml" --csv "$OUT/measured.csv" --quiet

# the log: the run's CSV as it is (header line skipped), t, the input in
# percent, the sensor's reading in m
cat >"$OUT/measured.yaml" <<'Y'
file: measured.csv
columns: [t, u, -, -, -, -, -, -, -, -, -, -, y]
units: {y: m, u: percent}
Y

# what we believe before the fit: height decay, drag and lag 30 % off
cat >"$OUT/start.yaml" <<'Y'
# FloatShield, a-priori values 30 % off (examples/fit/floatshield_demo.sh)
preset: floatshield
fan: {height_decay: 6.5}            # 1.3 x 5 1/s
sphere: {drag_coeff: 5.3123e-4}     # 1.3 x the preset's 4.086e-4 kg/m
motor: {time_constant: 0.3426}      # 0.7 x the preset's 0.489 s
initial: {airspeed: 9.602}
Y
"$LEV" fit "$OUT/start.yaml" --log "$OUT/measured.yaml" \
    --fit fan.height_decay,sphere.drag_coeff,motor.time_constant,log.delay \
    --bounds log.delay=0:0.2 --starts 4 --jobs 2 \
    --json "$OUT/fit.json" --out "$OUT/calibrated.yaml" --plot "$OUT/fit.png"

# replay the log through the calibrated scene, the measurement as a ghost; the
# fitted delay goes into the replay's descriptor (the log terms are comments
# in calibrated.yaml: they belong to the log, not to the rig)
delay=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["params"]["log.delay"]["value"])' "$OUT/fit.json")
sed "s/^units:/delay: $delay\nunits:/" "$OUT/measured.yaml" >"$OUT/replay_log.yaml"
"$LEV" run "$OUT/calibrated.yaml" --set input.type=log --set "input.log=$OUT/replay_log.yaml" \
    --set "render.measured=$OUT/replay_log.yaml" --set duration=10 \
    --snapshot 5.8="$OUT/replay.png" --summary "$OUT/replay.json" --quiet
echo "fit demo: wrote $OUT/fit.json, fit.png, calibrated.yaml, replay.png"
