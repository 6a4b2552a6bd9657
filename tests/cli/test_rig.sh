# The second rig (preset balltube_tud: fan.model gap_flow, motor.model pt2) and
# the model-mismatch scenes from the command line.
. tests/cli/lib.sh
T="timeout 60"

# --- scenes run; the PT2 motor's i_a column is 0 ------------------------------------
for s in balltube_tud_hover balltube_tud_pulse balltube_tud_pid mismatch_paper mismatch_gap_flow; do
    expect_exit "run $s exits 0" 0 $T "$LEV" run scenes/$s.yaml --quiet --csv "$TMP/$s.csv"
done
awk -F, 'NR > 1 && $3 != 0 { bad = 1 } END { exit bad }' "$TMP/balltube_tud_pulse.csv" &&
    pass "pt2: the i_a column holds 0" || fail "pt2: the i_a column holds 0"
awk -F, 'NR > 1 && ($5 < 0.7199 || $5 > 0.7201) { bad = 1 } END { exit bad }' "$TMP/balltube_tud_hover.csv" &&
    pass "balltube_tud hover: the ball stays at 0.72 m" || fail "balltube_tud hover stays put"
awk -F, 'NR > 1 && $5 > m { m = $5 } END { exit !(m > 0.2) }' "$TMP/balltube_tud_pulse.csv" &&
    pass "balltube_tud pulse lifts the ball above 0.2 m" || fail "balltube_tud pulse lifts the ball"
# PID holds the last set-point (0.5 m) within 2 cm over the last 3 s
awk -F, 'NR > 1 && $1 >= 27 && ($5 < 0.48 || $5 > 0.52) { bad = 1 } END { exit bad }' "$TMP/balltube_tud_pid.csv" &&
    pass "balltube_tud PID holds 0.5 m" || fail "balltube_tud PID holds 0.5 m"
# the gap-flow keys of the paper preset default to the values that share its hover point
$T "$LEV" run scenes/mismatch_paper.yaml --quiet --set fan.model=gap_flow --csv "$TMP/mm_set.csv" 2>"$TMP/err"
cmp -s "$TMP/mm_set.csv" "$TMP/mismatch_gap_flow.csv" &&
    pass "fan.model=gap_flow on the paper preset = the explicit mismatch scene" ||
    fail "fan.model=gap_flow on the paper preset = the explicit mismatch scene"
cmp -s "$TMP/mismatch_paper.csv" "$TMP/mismatch_gap_flow.csv" &&
    fail "the two laws differ under the same controller" || pass "the two laws differ under the same controller"

# --- analyze on the other laws --------------------------------------------------------
expect_exit "analyze balltube_tud exits 0" 0 "$LEV" analyze scenes/balltube_tud_hover.yaml
expect_grep "analyze: gap-flow hover formula" "A_gap sqrt(m g / k_L) / k_V = 472.708 rad/s" "$TMP/out"
expect_grep "analyze: pt2 hover voltage" "omega\* / k_s = 7.50149 V" "$TMP/out"
expect_grep "analyze: the gap law's damping" "dvy'/dvy .*-11.7378" "$TMP/out"
expect_exit "analyze --json balltube_tud exits 0" 0 "$LEV" analyze scenes/balltube_tud_hover.yaml --json
/usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["fan_model"] == "gap_flow" and d["motor_model"] == "pt2", d
assert d["states"][0] == "omega_dot"
assert abs(d["equilibrium"]["omega"] - 472.708) < 1e-3
assert abs(d["A"][3][3] + 11.7378) < 1e-4
' "$TMP/out" && pass "analyze --json: models, states, equilibrium, damping" || fail "analyze --json balltube_tud"
expect_exit "analyze --paper on gap_flow/pt2 exits 2" 2 "$LEV" analyze scenes/balltube_tud_hover.yaml --paper
expect_grep "analyze --paper says why" "paper's eq. 28 variant describes fan.model paper with motor.model dc only" "$TMP/err"
expect_exit "analyze --bode on gap_flow/pt2 exits 0" 0 "$LEV" analyze scenes/balltube_tud_hover.yaml --bode "$TMP/b.png"
[ -s "$TMP/b.png" ] && pass "bode of the gap-flow model written" || fail "bode of the gap-flow model written"
expect_exit "analyze mismatch_gap_flow (paper motor, gap law) exits 0" 0 "$LEV" analyze scenes/mismatch_gap_flow.yaml
expect_grep "mismatch: same hover speed as the paper" "= 487.962 rad/s" "$TMP/out"

# --- what the other laws refuse -------------------------------------------------------
expect_exit "paper-linear on balltube_tud exits 2" 2 "$LEV" run scenes/balltube_tud_pulse.yaml --model paper-linear --csv "$TMP/pl.csv"
[ ! -e "$TMP/pl.csv" ] && pass "no csv after paper-linear refused" || fail "no csv after paper-linear refused"
expect_exit "linear model of balltube_tud exits 0" 0 "$LEV" run scenes/balltube_tud_pulse.yaml --model linear --quiet --csv "$TMP/l.csv"
expect_exit "state_feedback on a pt2 motor exits 2" 2 "$LEV" run scenes/balltube_tud_pid.yaml --set input.type=state_feedback --set 'input.q=[0, 0, 100, 1]' --csv "$TMP/sf.csv"
expect_grep "state_feedback refusal names pid" "use input.type pid" "$TMP/err"
expect_exit "state_feedback with the gap law on the DC motor exits 0" 0 $T "$LEV" run scenes/lqr_setpoints.yaml --set fan.model=gap_flow --quiet --csv "$TMP/lq.csv"
expect_exit "a pt2 key with a dc motor exits 2" 2 "$LEV" run scenes/default.yaml --set motor.gain=60 --csv "$TMP/x.csv"
expect_grep "--set pt2 key names the key" "motor.gain: is not used by motor.model dc" "$TMP/err"

# --- sweeps/mismatch.yaml: every case of its grid is a valid run of its scene --------
for fm in paper gap_flow; do
    for kp in 2.0 3.14 5.0; do
        expect_exit "sweeps/mismatch.yaml case fan.model=$fm input.kp=$kp" 0 $T "$LEV" run \
            scenes/mismatch_paper.yaml --quiet --set duration=16 --set fan.model=$fm \
            --set input.kp=$kp --set seed=3 --csv /dev/null
    done
done
grep -q '^scene: ../scenes/mismatch_paper.yaml$' sweeps/mismatch.yaml &&
    grep -q '^  fan.model: \[paper, gap_flow\]$' sweeps/mismatch.yaml &&
    grep -q '^  input.kp: \[2.0, 3.14, 5.0\]$' sweeps/mismatch.yaml &&
    pass "sweeps/mismatch.yaml names the cases run above" || fail "sweeps/mismatch.yaml names the cases run above"

# --- the sweep itself (levitator sweep): 18 cases; at every gain and seed the PID tuned
# on the paper's law overshoots more on the gap law -------------------------------------
expect_exit "sweep sweeps/mismatch.yaml exits 0" 0 timeout 300 "$LEV" sweep sweeps/mismatch.yaml --jobs 2 --out "$TMP/sw" --quiet
/usr/bin/python3 -c '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 18, len(rows)
ov = {(r["fan.model"], r["input.kp"], r["seed"]): float(r["control.1.overshoot"]) for r in rows}
for (f, kp, seed), v in ov.items():
    if f == "paper":
        assert ov[("gap_flow", kp, seed)] > v, (kp, seed, v, ov[("gap_flow", kp, seed)])
assert all(r["ok"] == "1" for r in rows)
' "$TMP/sw/summary.csv" && pass "sweep: 18 cases, the gap law overshoots more at every gain and seed" ||
    fail "sweep: 18 cases, the gap law overshoots more at every gain and seed"
