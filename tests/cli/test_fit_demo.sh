#!/bin/sh
# examples/fit/floatshield_demo.sh (README, "Calibrate to your rig"; make
# fit-demo) as a user runs it: the log made by the simulator's own sensor
# model from known values, the fit from 30 % off finds them again (height
# decay, drag, lag within 2 %, the sensor's 25 ms delay within 5 ms), the
# calibrated scene replays the log with fit % above 98, the figure and the
# replay frame are written.
. "$(dirname "$0")/lib.sh"
if sh examples/fit/floatshield_demo.sh "$LEV" "$TMP/fit" >"$TMP/out" 2>&1; then
    pass "fit demo runs"
else
    fail "fit demo runs" "$(tail -n 5 "$TMP/out")"
fi
python3 - "$TMP/fit/fit.json" "$TMP/fit/replay.json" <<'P' >"$TMP/chk" 2>&1 && pass "fit demo: the known values found again, the replay fits" || fail "fit demo: values" "$(cat "$TMP/chk")"
import json, sys
p = json.load(open(sys.argv[1]))["params"]
truth = {"fan.height_decay": 5.0, "sphere.drag_coeff": 4.0863481043405835e-4,
         "motor.time_constant": 0.4893655948408574}
for k, v in truth.items():
    err = abs(p[k]["value"] - v) / v
    print(k, p[k]["value"], "%.3f %%" % (100 * err))
    assert err < 0.02, k
assert abs(p["log.delay"]["value"] - 0.025) < 0.005, p["log.delay"]
fp = json.load(open(sys.argv[2]))["measured"]["fit_percent"]
print("replay fit %", fp)
assert fp > 98.0, fp
P
for f in fit.png replay.png calibrated.yaml; do
    [ -s "$TMP/fit/$f" ] && pass "fit demo wrote $f" || fail "fit demo wrote $f"
done
