# The run summary (--summary) against the run's own CSV and events, and the
# scene's expectations (expect:): every operator and window, exit 0 / 3 / 2.
. tests/cli/lib.sh
PY=/usr/bin/python3

# ---- summary numbers = those recomputed from the CSV (every step) and events --
summary_vs_csv() {   # NAME Y0 SCENE [ARGS...]
    name=$1; y0=$2; shift 2
    rm -f "$TMP/r.csv" "$TMP/e.csv" "$TMP/s.json"
    timeout 120 "$LEV" run "$@" --set output.csv_period=0 --csv "$TMP/r.csv" --events "$TMP/e.csv" \
        --summary "$TMP/s.json" --quiet 2>"$TMP/err"
    rc=$?
    if [ "$rc" -ne 0 ]; then fail "summary_$name" "exit $rc" "$(head -c 300 "$TMP/err")"; return; fi
    if $PY tests/cli/check_summary.py "$TMP/s.json" "$TMP/r.csv" "$TMP/e.csv" 0.001 "$y0" >"$TMP/chk"; then
        pass "summary_$name"; else fail "summary_$name" "$(head -n 12 "$TMP/chk")"; fi
}
# open loop with wall and grille contacts (disturbance), a saturated command
# (12 V > v_max, the current limit), closed loop (PID and LQR step responses)
summary_vs_csv wall_contact 0.475 scenes/wall_contact.yaml --set duration=5
summary_vs_csv saturation 0 scenes/saturation.yaml
summary_vs_csv pid 0.2 scenes/pid_setpoints.yaml
summary_vs_csv lqr 0.2 scenes/lqr_setpoints.yaml
# the test can fail: a summary one part in 1e9 off is caught
$PY - "$TMP/s.json" "$TMP/s2.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1])); s["y"]["max"] += 1e-8; json.dump(s, open(sys.argv[2], "w"))
PYEOF
if $PY tests/cli/check_summary.py "$TMP/s2.json" "$TMP/r.csv" "$TMP/e.csv" 0.001 0.2 >/dev/null; then
    fail summary_check_can_fail; else pass summary_check_can_fail; fi

# the keys of the contract, in order; null (not NaN) where undefined
"$LEV" run scenes/hover.yaml --set duration=0.2 --summary - --quiet >"$TMP/h.json" 2>"$TMP/err"
if $PY - "$TMP/h.json" <<'PYEOF'
import json, sys
text = open(sys.argv[1]).read()
assert "NaN" not in text and "Infinity" not in text
s = json.loads(text)
want = ["scene", "ok", "verdict", "error", "exit", "steps", "simulated_time", "wall_time", "y",
        "contact", "saturated", "control", "expectations", "trace"]
assert list(s)[:len(want)] == want, list(s)
assert s["ok"] is True and s["verdict"] == "pass" and s["error"] is None and s["exit"] == 0
assert s["control"] is None and s["trace"]["setpoint"] is None
assert s["steps"] == 200 and abs(s["simulated_time"] - 0.2) < 1e-12
assert list(s["y"]) == ["min", "max", "final", "mean"]
assert list(s["contact"]) == ["grille", "wall", "cap"]
for c in s["contact"].values(): assert list(c) == ["time", "count", "peak_penetration"]
assert 2 <= len(s["trace"]["t"]) <= 200 and s["trace"]["t"][0] == 0 and abs(s["trace"]["t"][-1] - 0.2) < 1e-12
PYEOF
then pass summary_keys_stdout; else fail summary_keys_stdout "$(head -c 400 "$TMP/h.json")"; fi
expect_exit summary_same_as_csv_refused 2 "$LEV" run scenes/hover.yaml --csv - --summary -

# ---- expectations: every operator, both ways ------------------------------------
# 0.5 s at dt = 1 ms is exactly 500 steps (the contract's step count)
ops_true='["steps < 501", "steps <= 500", "steps > 499", "steps >= 500", "steps == 500", "steps != 499"]'
ops_false='["steps < 500", "steps <= 499", "steps > 500", "steps >= 501", "steps == 499", "steps != 500"]'
expect_exit expect_all_hold_exit0 0 "$LEV" run scenes/hover.yaml --set duration=0.5 --set "expect=$ops_true" \
    --summary "$TMP/t.json" --quiet
$PY -c "import json,sys; s=json.load(open('$TMP/t.json')); sys.exit(not (s['ok'] and all(e['ok'] and e['value']==500 for e in s['expectations']) and len(s['expectations'])==6))" &&
    pass expect_all_hold_summary || fail expect_all_hold_summary "$(grep -A8 expectations "$TMP/t.json")"
rm -f "$TMP/f.csv"
expect_exit expect_all_fail_exit3 3 "$LEV" run scenes/hover.yaml --set duration=0.5 --set "expect=$ops_false" \
    --summary "$TMP/f.json" --csv "$TMP/f.csv" --quiet
[ "$(grep -c 'expectation failed' "$TMP/err")" -eq 6 ] && pass expect_each_failure_on_stderr ||
    fail expect_each_failure_on_stderr "$(cat "$TMP/err")"
expect_grep expect_failure_value 'steps == 499 (value 500)' "$TMP/err"
[ "$(wc -l <"$TMP/f.csv")" -eq 502 ] && pass expect_fail_outputs_written || fail expect_fail_outputs_written
$PY -c "import json,sys; s=json.load(open('$TMP/f.json')); sys.exit(not (s['ok'] is False and s['verdict']=='fail' and s['exit']==3 and not any(e['ok'] for e in s['expectations'])))" &&
    pass expect_fail_summary || fail expect_fail_summary

# ---- windows: the fall from 0.9 m with the fan off, quadratic drag --------------
# terminal speed vt = sqrt(g m / B) = 0.935 m/s: y(t) = 0.9 - (vt^2 / g) ln cosh(g t / vt),
# vt^2 / g = 0.0891 m: y(0.2) = 0.7734, y(0.3) = 0.6811; it lands when the
# drop reaches 0.9 m, t = 1.029 s, bounces (restitution 0.3) and rests on the grille
win='["y.max over [0.2, 0.3] < 0.7740", "y.max over [0.2, 0.3] > 0.7730",
      "y.min over [0.2, 0.3] > 0.6805", "y.min over [0.2, 0.3] < 0.6815",
      "y.mean over [0, 0.1] > 0.87", "y.mean over [0, 0.1] < 0.9",
      "contact.grille.count over [0, 1.0] == 0", "contact.grille.count over [1.0, 1.2] >= 2",
      "contact.grille.time over [0, 1.0] == 0", "contact.grille.time over [1.0, 3] > 1.8",
      "contact.grille.time over [1.0, 3] < 1.97",
      "saturated.voltage.time over [0, 3] == 0", "contact.cap.count == 0"]'
ff="--set initial.omega=0 --set initial.i_a=0"
# shellcheck disable=SC2086
expect_exit expect_windows_hold 0 "$LEV" run scenes/freefall.yaml $ff --set "expect=$win" --summary "$TMP/w.json" --quiet
grep -q '"ok": false' "$TMP/w.json" && fail expect_windows_values "$(grep -A14 expectations "$TMP/w.json")" || pass expect_windows_values
# a window the other way fails with its value
# shellcheck disable=SC2086
expect_exit expect_window_fails 3 "$LEV" run scenes/freefall.yaml $ff --set 'expect=["y.max over [0.2, 0.3] < 0.5"]' --quiet
expect_grep expect_window_fail_value 'y.max over \[0.2, 0.3\] < 0.5 (value 0.773' "$TMP/err"
# error.max over a window (closed loop): right after the step from 0.2 to 0.5 m
# the error is the step, 0.3 m, plus the sag of y below 0.2 m before the fan
# catches up (under 1 mm)
expect_exit expect_error_max 0 "$LEV" run scenes/pid_setpoints.yaml --set duration=9 \
    --set 'expect=["error.max over [8, 8.05] > 0.25", "error.max over [8, 8.05] <= 0.301"]' --quiet

# ---- bad expectations: exit 2, FILE:LINE, nothing written ------------------------
mkdir -p "$TMP/sc"
cp scenes/hover.yaml "$TMP/sc/h.yaml"
printf 'expect:\n  - y.max < 1\n  - y.maxx < 1\n' >>"$TMP/sc/h.yaml"
line=$(grep -n 'y.maxx' "$TMP/sc/h.yaml" | cut -d: -f1)
rm -f "$TMP/bad.csv"
expect_exit expect_unknown_metric_exit2 2 "$LEV" run "$TMP/sc/h.yaml" --csv "$TMP/bad.csv" --summary "$TMP/bad.json"
expect_grep expect_unknown_metric_file_line "h.yaml:$line: expect: 'y.maxx < 1': unknown metric" "$TMP/err"
[ ! -e "$TMP/bad.csv" ] && [ ! -e "$TMP/bad.json" ] && pass expect_bad_nothing_written || fail expect_bad_nothing_written
for bad in 'y.max <' 'y.max ~ 1' 'y.max < one' 'y.max over [1] < 2' 'y.max over [2, 1] < 2' 'y.final over [0, 1] < 2' \
           'control.0.overshoot < 5' 'error.max over [0, 1] < 1' 'y.max < 1 extra' 'snapshot 1 matches nothere.png psnr >= 30' \
           'snapshot 99 matches x.png psnr >= 30' 'y.max < inf'; do
    "$LEV" run scenes/hover.yaml --set "expect=[\"$bad\"]" --csv "$TMP/bad.csv" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ "$rc" -eq 2 ] && grep -q -- "--set expect: '" "$TMP/err" && [ ! -e "$TMP/bad.csv" ]; then pass "expect_bad: $bad"
    else fail "expect_bad: $bad" "exit $rc" "$(cat "$TMP/err")"; fi
done
expect_exit expect_not_a_list 2 "$LEV" run scenes/hover.yaml --set 'expect=y.max < 1'
expect_grep expect_not_a_list_message 'expect: must be a list of strings' "$TMP/err"

# ---- snapshot expectation: the frame at 3 s of top_cap against its golden image ---
# (the frames' temporaries in a folder of this test's own: other tests run beside it)
mkdir -p "$TMP/td"; TMPDIR="$TMP/td"; export TMPDIR
mkdir -p "$TMP/sc/golden"
cp scenes/top_cap.yaml "$TMP/sc/top.yaml"
cp tests/golden/scene_top_cap.png "$TMP/sc/golden/top.png"
cp tests/golden/scene_default_rising.png "$TMP/sc/golden/other.png"
printf 'expect:\n  - snapshot 3.0 matches golden/top.png psnr >= 40\n' >>"$TMP/sc/top.yaml"
small="--set render.width=320 --set render.height=240 --set duration=3.0"
# shellcheck disable=SC2086
expect_exit expect_snapshot_matches 0 timeout 120 "$LEV" run "$TMP/sc/top.yaml" $small --summary "$TMP/snap.json" --quiet
sed -i 's#golden/top.png#golden/other.png#' "$TMP/sc/top.yaml"
# shellcheck disable=SC2086
expect_exit expect_snapshot_differs 3 timeout 120 "$LEV" run "$TMP/sc/top.yaml" $small --quiet
expect_grep expect_snapshot_value 'snapshot 3.0 matches golden/other.png psnr >= 40 (value ' "$TMP/err"
# a passing snapshot keeps nothing; a failing one keeps its frame and the
# difference beside the golden (golden/__diff_output__/other-actual.png,
# other-diff.png), names both in the message, and the frame kept is the frame
# rendered (the same pixels as a --snapshot of the same time)
D="$TMP/sc/golden/__diff_output__"
expect_grep expect_snapshot_names_frame "frame [^ ]*golden/__diff_output__/other-actual.png, difference [^ ]*golden/__diff_output__/other-diff.png" "$TMP/err"
# shellcheck disable=SC2086
timeout 120 "$LEV" run "$TMP/sc/top.yaml" $small --set 'expect=[]' --snapshot "3.0=$TMP/direct.png" --quiet 2>/dev/null
if [ -s "$D/other-diff.png" ] && "$LEV" imgdiff "$D/other-actual.png" "$TMP/direct.png" --max-diff 0 >/dev/null 2>&1; then
    pass expect_snapshot_keeps_frame_and_diff
else
    fail expect_snapshot_keeps_frame_and_diff "$(ls -A "$TMP/sc/golden" "$D" 2>&1)"
fi
# shellcheck disable=SC2086
timeout 120 "$LEV" test "$TMP/sc/top.yaml" $small --junit "$TMP/snap.xml" >/dev/null 2>&1
expect_grep expect_snapshot_junit_names_frame "frame [^ ]*golden/__diff_output__/other-actual.png, difference [^ ]*golden/__diff_output__/other-diff.png" "$TMP/snap.xml"
rm -rf "$D"
sed -i 's#golden/other.png#golden/top.png#' "$TMP/sc/top.yaml"
# shellcheck disable=SC2086
timeout 120 "$LEV" run "$TMP/sc/top.yaml" $small --quiet 2>/dev/null
[ ! -e "$D" ] && pass expect_snapshot_pass_keeps_nothing || fail expect_snapshot_pass_keeps_nothing
sed -i 's#golden/top.png#golden/other.png#' "$TMP/sc/top.yaml"
ls "${TMPDIR:-/tmp}"/levitator-expect-* >/dev/null 2>&1 && fail expect_snapshot_no_temporaries || pass expect_snapshot_no_temporaries
