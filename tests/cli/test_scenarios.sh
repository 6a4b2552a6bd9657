# levitator test: the shipped scenarios (tests/scenarios/*.yaml, physics checks
# written as expectations) pass; verdicts, the table, JUnit XML read by a real
# XML parser, the same results whatever --jobs, exit 0 / 1 / 2.
. tests/cli/lib.sh
PY=/usr/bin/python3

# ---- the scenarios -------------------------------------------------------------
n=$(ls tests/scenarios/*.yaml | wc -l)
[ "$n" -ge 12 ] && pass "scenarios: $n shipped" || fail "scenarios: at least 12" "$n"
expect_exit scenarios_all_pass 0 timeout 300 "$LEV" test tests/scenarios/*.yaml --jobs 2 --junit "$TMP/s.xml"
cp "$TMP/out" "$TMP/table"
[ "$(grep -c ' pass ' "$TMP/table")" -eq "$n" ] && pass scenarios_table_rows || fail scenarios_table_rows "$(cat "$TMP/table")"
if $PY - "$TMP/s.xml" "$n" <<'PYEOF'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
suite = root.find("testsuite")
n = int(sys.argv[2])
assert suite.get("tests") == str(n) and suite.get("failures") == "0" and suite.get("errors") == "0", suite.attrib
assert len(suite.findall("testcase")) == n
assert all(float(tc.get("time")) >= 0 for tc in suite.findall("testcase"))
PYEOF
then pass scenarios_junit; else fail scenarios_junit "$(head -c 600 "$TMP/s.xml")"; fi
[ ! -s "$TMP/err" ] && pass test_no_progress_line_off_tty || fail test_no_progress_line_off_tty "$(cat -A "$TMP/err" | head -c 300)"

# ---- verdicts: pass, fail, a bad scene, a missing file ---------------------------
cp scenes/hover.yaml "$TMP/ok.yaml"
cp scenes/hover.yaml "$TMP/fails.yaml"
printf 'expect:\n  - y.max < 0.4\n  - "steps == 1000"\n  - y.min > 0.47\n' >>"$TMP/fails.yaml"
cp scenes/hover.yaml "$TMP/bad.yaml"
printf 'expect:\n  - y.max <> 1\n' >>"$TMP/bad.yaml"
set -- "$TMP/ok.yaml" "$TMP/fails.yaml" "$TMP/bad.yaml" "$TMP/missing.yaml"
expect_exit test_mixed_exit1 1 "$LEV" test "$@" --set duration=1 --jobs 3 --junit "$TMP/m.xml" --summary "$TMP/m.json"
grep "fails.yaml" "$TMP/out" | grep -q ' fail .*y.max < 0.4 (value 0.475)' && pass test_table_failing_expectation ||
    fail test_table_failing_expectation "$(cat "$TMP/out")"
grep "bad.yaml" "$TMP/out" | grep -q ' error .*bad.yaml:[0-9]*: expect:' && pass test_table_error_message ||
    fail test_table_error_message "$(cat "$TMP/out")"
expect_grep test_table_counts '4 cases: 1 passed, 1 failed, 2 errors' "$TMP/out"
if $PY - "$TMP/m.xml" "$TMP" <<'PYEOF'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
s = root.find("testsuite")
assert (s.get("tests"), s.get("failures"), s.get("errors")) == ("4", "1", "2"), s.attrib
cases = {tc.get("name").rsplit("/", 1)[-1]: tc for tc in s.findall("testcase")}
assert cases["ok.yaml"].find("failure") is None and cases["ok.yaml"].find("error") is None
f = cases["fails.yaml"].find("failure")
assert f is not None and "y.max < 0.4 (value 0.475)" in f.text and "steps == 1000 (value 1000)" not in f.text
assert "1 of 3" in f.get("message"), f.get("message")
# the XML escapes: '<' of the expectation text came through
assert "<" in f.text
e = cases["bad.yaml"].find("error")
assert e is not None and "expect:" in e.get("message") and "<>" in e.get("message")
assert cases["missing.yaml"].find("error") is not None
PYEOF
then pass test_junit_parsed_counts; else fail test_junit_parsed_counts "$(cat "$TMP/m.xml")"; fi
$PY -c "
import json, sys
a = json.load(open('$TMP/m.json'))
assert [s['verdict'] for s in a] == ['pass', 'fail', 'error', 'error'], [s['verdict'] for s in a]
assert a[1]['exit'] == 3 and a[2]['exit'] == 2 and a[2]['error']
" && pass test_summary_array || fail test_summary_array "$(head -c 400 "$TMP/m.json")"

# ---- the same results whatever --jobs (but the wall times) ------------------------
strip() { $PY -c "
import json, sys
a = json.load(open(sys.argv[1]))
for s in a: s.pop('wall_time', None)
print(json.dumps(a, sort_keys=True))" "$1"; }
"$LEV" test tests/scenarios/hover_stays_put.yaml tests/scenarios/wall_hit_under_disturbance.yaml \
    tests/scenarios/pid_settles_within_budget.yaml tests/scenarios/free_fall_terminal_speed.yaml \
    --jobs 1 --summary "$TMP/j1.json" >/dev/null 2>&1
"$LEV" test tests/scenarios/hover_stays_put.yaml tests/scenarios/wall_hit_under_disturbance.yaml \
    tests/scenarios/pid_settles_within_budget.yaml tests/scenarios/free_fall_terminal_speed.yaml \
    --jobs 4 --summary "$TMP/j4.json" >/dev/null 2>&1
[ -s "$TMP/j1.json" ] && [ "$(strip "$TMP/j1.json")" = "$(strip "$TMP/j4.json")" ] && pass test_jobs_1_equals_jobs_4 ||
    fail test_jobs_1_equals_jobs_4
# ... and the same as a plain run of the scene
"$LEV" run tests/scenarios/wall_hit_under_disturbance.yaml --summary "$TMP/one.json" --quiet
$PY -c "
import json
a = json.load(open('$TMP/j4.json'))[1]; b = json.load(open('$TMP/one.json'))
a.pop('wall_time'); b.pop('wall_time'); assert a == b
" && pass test_case_equals_run || fail test_case_equals_run

# --junit - : the XML alone on stdout (the table moves to stderr)
"$LEV" test "$TMP/ok.yaml" --set duration=0.1 --junit - >"$TMP/j.xml" 2>"$TMP/err"
$PY -c "import sys, xml.etree.ElementTree as ET; ET.parse(sys.argv[1])" "$TMP/j.xml" && grep -q '1 passed' "$TMP/err" &&
    pass test_junit_stdout || fail test_junit_stdout "$(head -c 300 "$TMP/j.xml")"

# ---- bad usage: exit 2 ----------------------------------------------------------
expect_exit test_no_scene 2 "$LEV" test
expect_exit test_unknown_option 2 "$LEV" test "$TMP/ok.yaml" --bogus
expect_exit test_bad_jobs 2 "$LEV" test "$TMP/ok.yaml" --jobs 0
expect_exit test_help 0 "$LEV" test --help
