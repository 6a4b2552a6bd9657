#!/bin/sh
# levitator fit: recovery of known parameters from synthetic logs made by the
# simulator with a sensor model (noise, 1 mm quantization, a delay), for the
# paper's rig, balltube_tud (gap_flow, pt2) and floatshield (airspeed, lag),
# from starts 30 % off; validation fit % against the fit of the true values;
# header lines, white-space columns, percent input, y_sign -1, a delay; the
# calibrated scene loads and reproduces the truth; a ridge is named; bad
# input is exit 2 with nothing written.  The logs are made here (no
# third-party data); tests/cli/fit_synth.py is the sensor model.
. "$(dirname "$0")/lib.sh"
D=$(cd "$(dirname "$0")" && pwd)
FIT="timeout 120 $LEV fit"

# ---- the paper's rig: thrust and drag 30 % off ----------------------------
cat > "$TMP/truth.yaml" <<'Y'
preset: paper
duration: 6.0
dt: 0.001
output: {csv_period: 0.025}
input: {type: pulse_train, base: 3.0, start: 0.5, train: [[1.5, 3.6], [1.0, 2.9], [1.0, 3.5]]}
Y
cat > "$TMP/val.yaml" <<'Y'
preset: paper
duration: 6.0
dt: 0.001
output: {csv_period: 0.025}
input: {type: pulse_train, base: 3.0, start: 0.3, train: [[1.2, 3.5], [0.8, 3.0], [1.5, 3.4]]}
Y
cat > "$TMP/start.yaml" <<'Y'
# the paper's rig, 30 % off
preset: paper
dt: 0.001
fan:
  thrust_coeff: 1.0712e-7   # 1.3 x 8.24e-8
sphere:
  drag_coeff: 0.0157213     # 0.7 x 0.022459
input: {type: pulse_train, base: 3.0, start: 0.5, train: [[1.5, 3.6], [1.0, 2.9], [1.0, 3.5]]}
duration: 6.0
Y
$LEV run "$TMP/truth.yaml" --csv "$TMP/truth.csv" --quiet
$LEV run "$TMP/val.yaml" --csv "$TMP/val.csv" --quiet
# a header line and white-space columns, mm
python3 "$D/fit_synth.py" "$TMP/truth.csv" "$TMP/p1" --noise 0.0005 --quant 0.001 --header --sep space --seed 3
python3 "$D/fit_synth.py" "$TMP/val.csv" "$TMP/v1" --noise 0.0005 --quant 0.001 --seed 4
head -n 1 "$TMP/p1.txt" | grep -q height_mm && pass "paper: the log has a header line" || fail "paper: header"
$FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --validate "$TMP/v1.yaml" \
    --fit fan.thrust_coeff,sphere.drag_coeff --json "$TMP/p.json" --out "$TMP/cal.yaml" \
    --plot "$TMP/p.png" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -eq 0 ] && pass "paper: converged (exit 0)" || fail "paper: exit $rc" "$(cat "$TMP/err")"
vt=$(python3 "$D/fit_percent.py" "$TMP/v1.txt" "$TMP/val.csv" 1e-3 0 1)
if python3 "$D/fit_check.py" "$TMP/p.json" fan.thrust_coeff=8.24e-8 sphere.drag_coeff=0.022459 \
    --val-truth "$vt" --val-points 1 >"$TMP/chk"; then
    sed "s/^/    /" "$TMP/chk"
    pass "paper: thrust and drag within 2 % and 3 stderr; validation fit within 1 point"
else
    fail "paper: recovery" "$(cat "$TMP/chk")"
fi
[ -s "$TMP/p.png" ] && pass "paper: --plot wrote the figure" || fail "paper: no figure"
python3 - "$TMP/p.json" <<'P' && pass "paper: JSON has a 1d and a 3d entry per log, both plants agree" || fail "paper: JSON plants"
import json, sys
r = json.load(open(sys.argv[1]))
ids = r["fit"]["identification"]
assert [e["plant"] for e in ids] == ["1d", "3d"], ids
assert abs(ids[0]["fit_percent"] - ids[1]["fit_percent"]) < 0.5, ids
val = r["fit"]["validation"]
assert {e["mode"] for e in val} == {"frozen", "reestimated"}, val
assert set(r) >= {"params", "fit", "correlation", "converged", "iterations", "evaluations", "wall_time"}
assert set(r["params"]["fan.thrust_coeff"]) == {"value", "stderr", "start", "bounds"}
P
# the Jacobian's columns in two workers (one start): the same numbers
$FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --validate "$TMP/v1.yaml" \
    --fit fan.thrust_coeff,sphere.drag_coeff --jobs 2 --json "$TMP/pj.json" >/dev/null 2>&1
python3 - "$TMP/p.json" "$TMP/pj.json" <<'P' && pass "paper: the Jacobian over --jobs 2 gives the same fit" || fail "paper: --jobs 2 differs"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert all(a["params"][k]["value"] == b["params"][k]["value"] and
           a["params"][k]["stderr"] == b["params"][k]["stderr"] for k in a["params"]), (a, b)
assert a["iterations"] == b["iterations"]
P
# the calibrated scene keeps the comments, loads, and reproduces the truth
grep -q "^# the paper's rig, 30 % off" "$TMP/cal.yaml" && grep -q "# 1.3 x 8.24e-8" "$TMP/cal.yaml" &&
    pass "paper: --out keeps the user's comments" || fail "paper: --out comments" "$(cat "$TMP/cal.yaml")"
if $LEV run "$TMP/cal.yaml" --csv "$TMP/cal.csv" --quiet --set output.csv_period=0.025 &&
    python3 - "$TMP/cal.csv" "$TMP/truth.csv" <<'P'
import csv, sys
a = [float(r["y"]) for r in csv.DictReader(open(sys.argv[1]))]
b = [float(r["y"]) for r in csv.DictReader(open(sys.argv[2]))]
d = max(abs(x - y) for x, y in zip(a, b))
print("max |y - y_true| = %.3g m" % d)
sys.exit(0 if d < 2e-3 and len(a) == len(b) else 1)
P
then pass "paper: the calibrated scene runs and reproduces the truth within 2 mm"
else fail "paper: calibrated scene"; fi

# ---- replaying a log: input.type log, measured.* in the summary ----------
cat > "$TMP/replay.yaml" <<'Y'
preset: paper
duration: 6.0
dt: 0.001
input: {type: log, log: p1.yaml}
Y
pt=$(python3 "$D/fit_percent.py" "$TMP/p1.txt" "$TMP/truth.csv" 1e-3 0 1)
if $LEV run "$TMP/replay.yaml" --summary "$TMP/rs.json" --quiet && python3 - "$TMP/rs.json" "$pt" <<'P'
import json, sys
m = json.load(open(sys.argv[1]))["measured"]
print(m, sys.argv[2])
assert abs(m["fit_percent"] - float(sys.argv[2])) < 0.01, m
assert 0.4 < m["rmse_mm"] < 0.8, m      # the sensor's 0.5 mm noise and 1 mm steps
P
then pass "input.type log: replayed, measured.fit_percent as computed from the truth"
else fail "input.type log: summary"; fi
printf 'preset: paper\ninput: {type: log, log: nope.yaml}\n' > "$TMP/rb.yaml"
expect_exit "input.type log, missing log: exit 2" 2 $LEV run "$TMP/rb.yaml"
expect_grep "input.type log, missing log: named" "rb.yaml:2: input.log: .*nope.yaml: cannot read" "$TMP/err"

# render.measured: the measured ball as a ghost beside the tube, its height in the chart
cat > "$TMP/ghost.yaml" <<'Y'
preset: paper
duration: 3.0
dt: 0.001
input: {type: log, log: p1.yaml}
render: {measured: p1.yaml, width: 320, height: 240}
Y
if timeout 60 $LEV run "$TMP/ghost.yaml" --snapshot 2.5="$TMP/ghost.png" --quiet &&
    timeout 60 $LEV run "$TMP/ghost.yaml" --set render.measured=p1.txt --snapshot 2.5="$TMP/x.png" --quiet 2>/dev/null; then
    fail "render.measured: a data file instead of a descriptor was accepted"
else
    [ -s "$TMP/ghost.png" ] && pass "render.measured: a snapshot with the ghost" || fail "render.measured: no snapshot"
fi
sed '/measured:/d; s/render: {measured: p1.yaml, /render: {/' "$TMP/ghost.yaml" > "$TMP/noghost.yaml"
timeout 60 $LEV run "$TMP/noghost.yaml" --snapshot 2.5="$TMP/noghost.png" --quiet
timeout 60 $LEV imgdiff "$TMP/noghost.png" "$TMP/ghost.png" --max-diff 0 >/dev/null 2>&1
[ $? -eq 1 ] && pass "render.measured: the ghost and the trace change the picture" || fail "render.measured: same picture"

# ---- balltube_tud: percent input, y_sign -1 (from the top), a 50 ms delay --
cat > "$TMP/bt.yaml" <<'Y'
preset: balltube_tud
duration: 8.0
dt: 0.001
output: {csv_period: 0.025}
initial: {omega: 441.106428}   # k_s x 7 V: the fan at its steady state for the base input
input: {type: pulse_train, base: 7.0, start: 0.5, train: [[2.0, 8.0], [1.5, 7.2], [2.0, 7.9]]}
Y
cat > "$TMP/bt_start.yaml" <<'Y'
preset: balltube_tud
dt: 0.001
fan: {force_coeff: 2.9545e-4}      # 1.3 x 2.27269527471e-4
motor: {time_constant: 0.1733}     # 0.7 x 0.24757155405
initial: {omega: 441.106428}
Y
$LEV run "$TMP/bt.yaml" --csv "$TMP/bt.csv" --quiet
python3 "$D/fit_synth.py" "$TMP/bt.csv" "$TMP/b1" --noise 0.0003 --quant 0.001 --delay-rows 2 \
    --uunit percent --vmax 12 --sign -1 --yoff 1.44 --header --sep space --seed 5
grep -q "y_sign: -1" "$TMP/b1.yaml" && grep -q "u: percent" "$TMP/b1.yaml" &&
    pass "balltube: the log is in percent, measured from the top" || fail "balltube: log"
$FIT "$TMP/bt_start.yaml" --log "$TMP/b1.yaml" --fit fan.force_coeff,motor.time_constant,log.delay \
    --bounds log.delay=0:0.2 --bounds fan.force_coeff=1e-4:5e-4 --bounds motor.time_constant=0.05:0.6 \
    --starts 4 --jobs 2 --json "$TMP/b.json" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -eq 0 ] && pass "balltube: converged" || fail "balltube: exit $rc" "$(cat "$TMP/err")"
if python3 "$D/fit_check.py" "$TMP/b.json" fan.force_coeff=2.27269527471e-4 \
    motor.time_constant=0.24757155405 log.delay=0.05 --abs log.delay=0.005 >"$TMP/chk"; then
    sed "s/^/    /" "$TMP/chk"
    pass "balltube: k_L and T within 2 % and 3 stderr, the delay within 5 ms and 3 stderr"
else
    fail "balltube: recovery" "$(cat "$TMP/chk")"
fi
# the same fit with one worker gives the same numbers (the pool changes nothing)
$FIT "$TMP/bt_start.yaml" --log "$TMP/b1.yaml" --fit fan.force_coeff,motor.time_constant,log.delay \
    --bounds log.delay=0:0.2 --bounds fan.force_coeff=1e-4:5e-4 --bounds motor.time_constant=0.05:0.6 \
    --starts 4 --jobs 1 --json "$TMP/b1j.json" >/dev/null 2>&1
python3 - "$TMP/b.json" "$TMP/b1j.json" <<'P' && pass "balltube: --jobs 2 and --jobs 1 agree" || fail "balltube: jobs differ"
import json, sys
a, b = (json.load(open(f))["params"] for f in sys.argv[1:])
assert all(a[k]["value"] == b[k]["value"] for k in a), (a, b)
P

# ---- floatshield: height decay, drag and lag 30 % off ---------------------
cat > "$TMP/fs.yaml" <<'Y'
preset: floatshield
duration: 10.0
dt: 0.001
fan: {height_decay: 5.0}
output: {csv_period: 0.025}
initial: {airspeed: 9.602}
input:
  type: steps
  steps: [[0, 45], [0.5, 48], [2.5, 46], [4.5, 49], [6.5, 45.5], [8.5, 47.5]]
Y
cat > "$TMP/fs_start.yaml" <<'Y'
preset: floatshield
dt: 0.001
fan: {height_decay: 6.5}            # 1.3 x 5
sphere: {drag_coeff: 5.3123e-4}     # 1.3 x 4.08635e-4
motor: {time_constant: 0.3426}      # 0.7 x 0.48937
initial: {airspeed: 9.602}
Y
$LEV run "$TMP/fs.yaml" --csv "$TMP/fs.csv" --quiet
python3 "$D/fit_synth.py" "$TMP/fs.csv" "$TMP/f1" --noise 0.0005 --quant 0.001 --uunit percent --vmax 100 --seed 7
$FIT "$TMP/fs_start.yaml" --log "$TMP/f1.yaml" --fit fan.height_decay,sphere.drag_coeff,motor.time_constant \
    --json "$TMP/f.json" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -eq 0 ] && pass "floatshield: converged" || fail "floatshield: exit $rc" "$(cat "$TMP/err")"
# B = 0.5 C_d rho 2 pi r^2 and T = a*/(2 g), the preset's a-priori values
if python3 "$D/fit_check.py" "$TMP/f.json" fan.height_decay=5 sphere.drag_coeff=4.0863481043405835e-4 \
    motor.time_constant=0.4893655948408574 >"$TMP/chk"; then
    sed "s/^/    /" "$TMP/chk"
    pass "floatshield: k_h, B and T within 2 % and 3 stderr"
else
    fail "floatshield: recovery" "$(cat "$TMP/chk")"
fi
# the simulator's own sensor model (sensor.*: 0.5 mm noise, 1 mm steps, 50 ms late; the
# y_measured column of an open-loop run), the delay fitted too
$LEV run "$TMP/fs.yaml" --csv "$TMP/fss.csv" --quiet --set sensor.delay=0.05 \
    --set sensor.noise_std=0.0005 --set sensor.quantization=0.001
python3 "$D/fit_synth.py" "$TMP/fss.csv" "$TMP/fss" --ycol y_measured --uunit percent --vmax 100
$FIT "$TMP/fs_start.yaml" --log "$TMP/fss.yaml" --bounds log.delay=0:0.2 \
    --fit fan.height_decay,sphere.drag_coeff,motor.time_constant,log.delay --json "$TMP/fss.json" >/dev/null 2>&1
if python3 "$D/fit_check.py" "$TMP/fss.json" fan.height_decay=5 sphere.drag_coeff=4.0863481043405835e-4 \
    motor.time_constant=0.4893655948408574 log.delay=0.05 --abs log.delay=0.005 >"$TMP/chk"; then
    sed "s/^/    /" "$TMP/chk"
    pass "floatshield, the simulator's sensor: k_h, B, T within 2 % and 3 stderr, the delay within 5 ms"
else
    fail "floatshield: simulator's sensor" "$(cat "$TMP/chk")"
fi
# validation on a second log: frozen fit % within 1 point of the true values'
cat > "$TMP/fsv.yaml" <<'Y'
preset: floatshield
duration: 10.0
dt: 0.001
fan: {height_decay: 5.0}
output: {csv_period: 0.025}
initial: {airspeed: 9.602}
input:
  type: steps
  steps: [[0, 45], [0.5, 47], [3.0, 48.5], [5.0, 45.8], [7.5, 48]]
Y
$LEV run "$TMP/fsv.yaml" --csv "$TMP/fsv.csv" --quiet
python3 "$D/fit_synth.py" "$TMP/fsv.csv" "$TMP/fv1" --noise 0.0005 --quant 0.001 --uunit percent --vmax 100 --seed 8
$FIT "$TMP/fs_start.yaml" --log "$TMP/f1.yaml" --validate "$TMP/fv1.yaml" \
    --fit fan.height_decay,sphere.drag_coeff,motor.time_constant --json "$TMP/fv.json" >/dev/null 2>&1
vt=$(python3 "$D/fit_percent.py" "$TMP/fv1.txt" "$TMP/fsv.csv" 1e-3 0 1)
if python3 "$D/fit_check.py" "$TMP/fv.json" --val-truth "$vt" --val-points 1 >"$TMP/chk"; then
    sed "s/^/    /" "$TMP/chk"
    pass "floatshield: validation fit within 1 point of the true values'"
else
    fail "floatshield: validation" "$(cat "$TMP/chk")"
fi
# two iterations from 30 % off: not converged: exit 1, the outputs written and marked; a key
# the file's flow section lacks is written into it
$FIT "$TMP/fs_start.yaml" --log "$TMP/f1.yaml" --fit fan.height_decay,motor.gain --max-iter 2 \
    --json "$TMP/nc.json" --out "$TMP/nc.yaml" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -eq 1 ] && grep -q '"converged": false' "$TMP/nc.json" && grep -q "NOT CONVERGED" "$TMP/nc.yaml" &&
    pass "not converged: exit 1, the JSON and the calibrated scene marked" || fail "not converged: exit $rc" "$(cat "$TMP/out" "$TMP/err")"
grep -q "^motor: {gain: [0-9.e-]*, time_constant: 0.3426}" "$TMP/nc.yaml" && $LEV run "$TMP/nc.yaml" --quiet --set duration=0.1 &&
    pass "--out: a key written into a flow section, the scene runs" || fail "--out flow section" "$(cat "$TMP/nc.yaml")"
# the input gain and offset cannot be told apart: a ridge, named
$FIT "$TMP/fs.yaml" --log "$TMP/f1.yaml" --fit motor.gain,log.u_offset --set motor.gain=0.22 \
    --json "$TMP/r.json" >"$TMP/out" 2>"$TMP/err"
grep -q "warning: motor.gain and log.u_offset are correlated" "$TMP/err" &&
    grep -q '"ridges": \[\["motor.gain", "log.u_offset"' "$TMP/r.json" &&
    pass "floatshield: gain vs offset reported as a ridge" || fail "floatshield: ridge" "$(cat "$TMP/err")"

# ---- the 3-D plant fits too (short) ---------------------------------------
$FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit fan.thrust_coeff --set sphere.drag_coeff=0.022459 \
    --plant 3d --json "$TMP/p3.json" >/dev/null 2>&1
python3 - "$TMP/p3.json" <<'P' && pass "--plant 3d fits the thrust" || fail "--plant 3d"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["fit"]["identification"][0]["plant"] == "3d"
assert abs(r["params"]["fan.thrust_coeff"]["value"] / 8.24e-8 - 1) < 0.02, r["params"]
P

# ---- bad input: exit 2, nothing written, nothing clobbered ----------------
printf '1 2\n3 x\n' > "$TMP/bad.txt"
printf 'file: bad.txt\nperiod: 0.025\ncolumns: [y, u]\n' > "$TMP/bad.yaml"
echo keep > "$TMP/keep.json"
expect_exit "bad log cell: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/bad.yaml" --fit sphere.drag_coeff --json "$TMP/keep.json"
expect_grep "bad log cell: file:line: column" "bad.txt:2: u: not a number" "$TMP/err"
[ "$(cat "$TMP/keep.json")" = keep ] && pass "bad log: the existing --json kept" || fail "bad log: --json clobbered"
expect_exit "unknown key: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit fan.thrust --json "$TMP/new.json"
expect_grep "unknown key: named" "fan.thrust: not a numeric scene key" "$TMP/err"
[ ! -e "$TMP/new.json" ] && pass "unknown key: nothing written" || fail "unknown key: wrote --json"
expect_exit "choice key: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit fan.model
expect_exit "bounds of a key not fitted: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit sphere.drag_coeff --bounds fan.thrust_coeff=1:2
expect_exit "bounds LO >= HI: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit sphere.drag_coeff --bounds sphere.drag_coeff=2:1
expect_exit "--out is the scene: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit sphere.drag_coeff --out "$TMP/start.yaml"
expect_exit "--out is the log's data: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit sphere.drag_coeff --out "$TMP/p1.txt"
expect_exit "missing log: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/nope.yaml" --fit sphere.drag_coeff
expect_exit "--plot with an unknown extension: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit sphere.drag_coeff --plot "$TMP/x.gif"
expect_exit "--plant 2d: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" --fit sphere.drag_coeff --plant 2d
expect_exit "no --fit: exit 2" 2 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml"
