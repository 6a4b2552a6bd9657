# The HTML report: `levitator report DIR` on synthetic sweep
# folders (tests/report/make_fixture.py: grid + seeds, and Monte Carlo
# samples), its exit codes, then the pages checked in headless Chromium
# (tests/report/check_report.py; skipped with a message when Chromium cannot
# start).  Screenshots: renders/report/{sweep,montecarlo,testrun}-{overview,detail,detail-end}.png
# Usage: tests/report/test_report.sh BUILD_DIR   (or LEV=path/levitator)
build=${1:-build}
LEV=${LEV:-$build/levitator}
. tests/cli/lib.sh
PY=/usr/bin/python3
SHOTS=renders/report
mkdir -p "$SHOTS"

# a real run's snapshot and video, shown in the case detail
if "$LEV" run scenes/pid_setpoints.yaml --set duration=1 --quiet --video "$TMP/media/video.mp4" \
        --snapshot 0.5="$TMP/media/snapshot.png" >"$TMP/run.out" 2>&1 ||
   { mkdir -p "$TMP/media" && "$LEV" run scenes/pid_setpoints.yaml --set duration=1 --quiet \
        --video "$TMP/media/video.mp4" --snapshot 0.5="$TMP/media/snapshot.png" >"$TMP/run.out" 2>&1; }; then
    pass "a short run for the media"
else
    fail "a short run for the media" "$(head -c 400 "$TMP/run.out")"
fi

# grid x seeds: 30 cases, some failed, 2 errors, case 28 missing, 3 with files
$PY tests/report/make_fixture.py "$TMP/sweep" 30 --files 3 --media "$TMP/media" >"$TMP/counts.json"
expect_exit "report DIR" 0 "$LEV" report "$TMP/sweep"
[ -s "$TMP/sweep/report.html" ] && pass "report DIR writes DIR/report.html" ||
    fail "report DIR writes DIR/report.html"
[ -s "$TMP/sweep/cases/0/detail.js" ] && [ ! -e "$TMP/sweep/cases/28/detail.js" ] &&
    pass "a detail.js per finished case" || fail "a detail.js per finished case" "$(ls "$TMP/sweep/cases/0")"
grep -q '"src":"run.csv"' "$TMP/sweep/cases/0/detail.js" && grep -q '"events":\[\["*0' "$TMP/sweep/cases/0/detail.js" &&
    pass "detail.js from run.csv and events.csv" || fail "detail.js from run.csv and events.csv" \
    "$(head -c 300 "$TMP/sweep/cases/0/detail.js")"
grep -q '"src":"summary"' "$TMP/sweep/cases/3/detail.js" && pass "detail.js from the summary's trace otherwise" ||
    fail "detail.js from the summary's trace otherwise"
if ls "$TMP/sweep" "$TMP/sweep/cases/0" | grep -q 'tmp-'; then fail "no temporary file left"; else pass "no temporary file left"; fi
grep -q 'src="http\|href="http' "$TMP/sweep/report.html" && fail "no network link in the page" || pass "no network link in the page"

# --out elsewhere: the links climb back to the sweep folder
mkdir -p "$TMP/elsewhere"
expect_exit "report DIR --out FILE" 0 "$LEV" report "$TMP/sweep" --out "$TMP/elsewhere/r.html"
expect_grep "--out FILE: case folders relative to FILE" '"d":"../sweep/cases/0"' "$TMP/elsewhere/r.html"

# exit codes
expect_exit "report --help" 0 "$LEV" report --help
expect_grep "report --help prints the usage" "^usage: levitator report DIR" "$TMP/out"
expect_exit "report without DIR" 2 "$LEV" report
expect_exit "report of a missing folder" 2 "$LEV" report "$TMP/none"
expect_exit "report with an unknown option" 2 "$LEV" report "$TMP/sweep" --frobnicate
expect_exit "report to an unwritable place" 1 "$LEV" report "$TMP/sweep" --out "$TMP/no/such/dir/r.html"
expect_grep "the I/O failure is named" "report: " "$TMP/err"
# an unreadable summary is listed as missing, with why
mkdir -p "$TMP/bad/cases/0" "$TMP/bad/cases/1"
echo '{"verdict": "pass", "ok": true}' >"$TMP/bad/cases/0/summary.json"
echo '{"verdict": ' >"$TMP/bad/cases/1/summary.json"
expect_exit "report of a folder without sweep.json" 0 "$LEV" report "$TMP/bad"
expect_grep "a broken summary is listed as missing" 'summary: ' "$TMP/bad/report.html"

# a summary.json that is a FIFO (nobody writes it) or a folder: listed as
# missing at once, never waited for
mkdir -p "$TMP/fifo/cases/0" "$TMP/fifo/cases/1" "$TMP/fifo/cases/2/summary.json"
echo '{"verdict": "pass", "ok": true}' >"$TMP/fifo/cases/0/summary.json"
mkfifo "$TMP/fifo/cases/1/summary.json"
expect_exit "report with a FIFO and a folder as summary.json ends" 0 timeout 20 "$LEV" report "$TMP/fifo"
[ "$(grep -o 'summary.json: not a regular file' "$TMP/fifo/report.html" | wc -l)" -ge 2 ] &&
    pass "... both listed as missing: not a regular file" ||
    fail "... both listed as missing: not a regular file" "$(grep -o '"e":"[^"]*"' "$TMP/fifo/report.html")"

# the summaries are parsed and the details written on several threads: the
# same bytes with one thread and with five (the page's "generated" minute aside)
$PY tests/report/make_fixture.py "$TMP/th1/s" 300 --files 6 >/dev/null
cp -R "$TMP/th1" "$TMP/th5"
LEV_REPORT_THREADS=1 "$LEV" report "$TMP/th1/s" >/dev/null 2>&1 &&
    LEV_REPORT_THREADS=5 "$LEV" report "$TMP/th5/s" >/dev/null 2>&1
gen='s/<span><i>generated<\/i> [^<]*<\/span>//'
if [ -s "$TMP/th1/s/report.html" ] && [ "$(sed "$gen" "$TMP/th1/s/report.html" | cksum)" = "$(sed "$gen" "$TMP/th5/s/report.html" | cksum)" ] &&
    diff -r -q "$TMP/th1/s/cases" "$TMP/th5/s/cases" >"$TMP/thdiff" 2>&1; then
    pass "one thread or five: the same report.html and detail.js files"
else
    fail "one thread or five: the same report.html and detail.js files" "$(head -5 "$TMP/thdiff")"
fi

# Monte Carlo samples: histograms
$PY tests/report/make_fixture.py "$TMP/mc" 60 --samples --files 2 >/dev/null
expect_exit "report of Monte Carlo samples" 0 "$LEV" report "$TMP/mc"

# in the browser
check_page() {   # NAME HTML [OPTIONS]
    n=$1; h=$2; shift 2
    $PY tests/report/check_report.py "$h" --shots "$SHOTS" --name "$n" "$@" >"$TMP/check.out" 2>&1
    rc=$?
    sed "s/^\(PASS\|FAIL\): /\1: $n: /" "$TMP/check.out"
    if grep -q '^report: skipped' "$TMP/check.out"; then return 0; fi
    [ $rc -eq 0 ] || grep -q '^FAIL' "$TMP/check.out" || fail "$n: check_report.py ran" "exit $rc"
}
check_page sweep "$TMP/sweep/report.html"
check_page montecarlo "$TMP/mc/report.html"
# a test run's page (no sweep folder, the detail inline), from tests/report/test_report_api.c
if [ -x "$build/tests/report/test_report_api" ]; then
    mkdir -p "$TMP/testrun"
    LEVREP_TEST_HTML="$TMP/testrun/tests.html" "$build/tests/report/test_report_api" >"$TMP/unit.out" 2>&1
    echo '{"cases": 3, "pass": 1, "fail": 1, "error": 1, "missing": 0}' >"$TMP/testrun.json"
    [ -s "$TMP/testrun/tests.html" ] && check_page testrun "$TMP/testrun/tests.html" --expect "$TMP/testrun.json" ||
        fail "testrun: page written by tests/report/test_report_api" "$(tail -n 5 "$TMP/unit.out")"
fi

# ---- the real thing: a sweep and a test run write their reports ------------
# a sweep of hover.yaml: 2 heights x 2 seeds, one expectation that fails for
# the lower height (the sphere hovers where it starts: y.max = initial.y; at
# 0 it rests on the grille, a contact event)
mkdir -p "$TMP/real"
cat >"$TMP/real/sweep.yaml" <<EOS
scene: $(pwd)/scenes/hover.yaml
set: {duration: 0.5, 'expect': ['y.max > 0.1']}
grid:
  initial.y: [0.4, 0.0]
seeds: [1, 2]
outputs: [csv, events]
EOS
expect_exit "sweep with a failing expectation (exit 3)" 3 "$LEV" sweep "$TMP/real/sweep.yaml" --out "$TMP/real/out" --jobs 2 --quiet
[ -s "$TMP/real/out/report.html" ] && pass "sweep writes DIR/report.html" ||
    fail "sweep writes DIR/report.html" "$(ls "$TMP/real/out")"
echo '{"cases": 4, "pass": 2, "fail": 2, "error": 0, "missing": 0}' >"$TMP/real.json"
[ -s "$TMP/real/out/report.html" ] && check_page realsweep "$TMP/real/out/report.html" --expect "$TMP/real.json"
# --collect rebuilds the same report (a sweep run through GNU Parallel or Slurm)
rm -f "$TMP/real/out/report.html"
expect_exit "sweep --collect" 0 "$LEV" sweep "$TMP/real/sweep.yaml" --out "$TMP/real/out" --collect --quiet
[ -s "$TMP/real/out/report.html" ] && pass "sweep --collect writes DIR/report.html" ||
    fail "sweep --collect writes DIR/report.html"
# levitator test --report: 3 scenarios that pass, a scene whose expectation fails, a bad scene
printf 'preset: paper\nduration: 0.3\ninitial: {y: 0.3, omega: hover, i_a: hover}\ninput: {type: constant, volts: hover}\nexpect: ["y.max > 0.5"]\n' >"$TMP/real/fails.yaml"
BAD=$(mktemp -d)   # its own folder, removed below
printf 'preset: paper\nduration: -1\n' >"$BAD/bad.yaml"
expect_exit "test --report with a failure and an error" 1 "$LEV" test tests/scenarios/hover_stays_put.yaml \
    tests/scenarios/cap_pins_at_9v.yaml tests/scenarios/command_12v_saturates.yaml \
    "$TMP/real/fails.yaml" "$BAD/bad.yaml" --jobs 2 --report "$TMP/real/tests.html"
echo '{"cases": 5, "pass": 3, "fail": 1, "error": 1, "missing": 0}' >"$TMP/realtest.json"
[ -s "$TMP/real/tests.html" ] && check_page realtest "$TMP/real/tests.html" --expect "$TMP/realtest.json" ||
    fail "test --report writes the page"
rm -rf "$BAD"
expect_exit "test --report - is refused" 2 "$LEV" test tests/scenarios/hover_stays_put.yaml --report -
