# levitator run: the CSV contract, outputs, determinism, bad input, signals.
. tests/cli/lib.sh

# --- the CSV contract -------------------------------------------------------
expect_exit "run default exits 0" 0 "$LEV" run scenes/default.yaml --csv "$TMP/d.csv" --events "$TMP/e.csv"
head -n 1 "$TMP/d.csv" | grep -q '^t,v,i_a,omega,y,vy' && pass "csv header starts with the contract columns" ||
    fail "csv header" "$(head -n 1 "$TMP/d.csv")"
rows=$(($(wc -l <"$TMP/d.csv") - 1))
[ "$rows" -eq 6001 ] && pass "one row per step from t = 0 (6 s at 1 ms)" || fail "row count" "got $rows, want 6001"
awk -F, 'NR==2 { exit !($1 == 0) }' "$TMP/d.csv" && pass "first row at t = 0" || fail "first row at t = 0"
expect_grep "summary names the scene" "scenes/default.yaml" "$TMP/err"
expect_grep "summary shows the height range" "height" "$TMP/err"
expect_grep "events file has a header" "^start,end,kind,impact_speed,peak_penetration" "$TMP/e.csv"
expect_grep "events: landing on the grille at about terminal speed" "grille,0.93" "$TMP/e.csv"

expect_exit "csv_period decimates" 0 "$LEV" run scenes/default.yaml --csv "$TMP/p.csv" --set output.csv_period=0.01
rows=$(($(wc -l <"$TMP/p.csv") - 1))
[ "$rows" -eq 601 ] && pass "601 rows at csv_period 10 ms" || fail "csv_period rows" "got $rows"

expect_exit "csv to stdout" 0 "$LEV" run scenes/freefall.yaml --csv - --quiet
head -n 1 "$TMP/out" | grep -q '^t,v,i_a,omega,y,vy' && pass "stdout csv header" || fail "stdout csv header"

# --- saturation: a 12 V command applies 9 V ------------------------------------
expect_exit "12 V command" 0 "$LEV" run scenes/top_cap.yaml --csv "$TMP/c.csv" --set input.volts=12 --events "$TMP/ce.csv"
awk -F, 'NR>1 { if ($2 > vmax) vmax = $2; if ($7 != 12) bad = 1 } END { exit !(vmax == 9 && !bad) }' "$TMP/c.csv" &&
    pass "applied voltage clamped to v_max = 9 V, commanded 12 V" || fail "saturation columns"
expect_grep "voltage saturation event" ",voltage," "$TMP/ce.csv"
awk -F, 'NR>1 && $5 > 0.95 + 0.0001 { bad = 1 } END { exit bad }' "$TMP/c.csv" &&
    pass "never above the cap (length - 2 radius + 0.1 mm)" || fail "cap bound"

# --- determinism ---------------------------------------------------------------
"$LEV" run scenes/wall_contact.yaml --set duration=5 --csv "$TMP/w1.csv" -q &&
"$LEV" run scenes/wall_contact.yaml --set duration=5 --csv "$TMP/w2.csv" -q &&
    cmp -s "$TMP/w1.csv" "$TMP/w2.csv" && pass "two runs give byte-identical CSV" || fail "determinism"
"$LEV" run scenes/wall_contact.yaml --set duration=5 --set seed=8 --csv "$TMP/w3.csv" -q &&
    ! cmp -s "$TMP/w1.csv" "$TMP/w3.csv" && pass "another seed gives another run" || fail "another seed gives another run"

# --- usage ---------------------------------------------------------------------
expect_exit "--help" 0 "$LEV" --help
expect_grep "--help lists run" "levitator run SCENE" "$TMP/out"
expect_exit "--version" 0 "$LEV" --version
expect_exit "unknown command" 2 "$LEV" fly scenes/default.yaml
expect_exit "no scene" 2 "$LEV" run
expect_exit "unknown option" 2 "$LEV" run scenes/default.yaml --bogus
expect_exit "missing scene file" 2 "$LEV" run "$TMP/nope.yaml" --csv "$TMP/nope.csv"
expect_grep "missing file is named" "nope.yaml" "$TMP/err"
[ ! -e "$TMP/nope.csv" ] && pass "no csv for a missing scene" || fail "no csv for a missing scene"

# --- bad scenes: exit 2, file:line: key, nothing written, nothing clobbered --------
bad() { # NAME YAML EXPECT
    printf '%s\n' "$2" >"$TMP/bad.yaml"
    echo "precious" >"$TMP/keep.csv"
    "$LEV" run "$TMP/bad.yaml" --csv "$TMP/keep.csv" --events "$TMP/keep_ev.csv" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ "$rc" -ne 2 ]; then fail "$1: exit 2" "got $rc"; return; fi
    if ! grep -q -- "$3" "$TMP/err"; then fail "$1: message" "want '$3' in: $(cat "$TMP/err")"; return; fi
    if [ "$(cat "$TMP/keep.csv")" != "precious" ] || [ -e "$TMP/keep_ev.csv" ]; then fail "$1: outputs untouched"; return; fi
    if ls "$TMP" | grep -q 'tmp-'; then fail "$1: no temporary left"; return; fi
    pass "$1"
}
bad "malformed yaml" "preset: paper
input: [unclosed" "bad.yaml:[0-9]*: YAML syntax error"
bad "unknown key" "preset: paper
sphere:
  mass: 0.002
  colour: red" "bad.yaml:4: sphere.colour"
bad "wrong type" "duration: ten" "bad.yaml:1: duration"
bad "negative mass" "sphere:
  mass: -0.002" "bad.yaml:2: sphere.mass"
bad "dt zero" "dt: 0" "bad.yaml:1: dt"
bad "radius >= tube radius" "sphere:
  radius: 0.03" "sphere.radius"
bad "unknown input type" "input:
  type: warp" "bad.yaml:2: input.type"
expect_exit "bad --set value" 2 "$LEV" run scenes/default.yaml --set sphere.mass=-1 --csv "$TMP/s.csv"
expect_grep "--set error names the key" "sphere.mass" "$TMP/err"
[ ! -e "$TMP/s.csv" ] && pass "no csv after a bad --set" || fail "no csv after a bad --set"
expect_exit "bad --set syntax" 2 "$LEV" run scenes/default.yaml --set novalue
for f in tests/bad_scenes/*.yaml; do
    [ -f "$f" ] || continue
    want=$(sed -n '1s/^# expect: //p' "$f")
    "$LEV" run "$f" --csv "$TMP/bs.csv" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ "$rc" -eq 2 ] && grep -qF -- "$want" "$TMP/err" && [ ! -e "$TMP/bs.csv" ]; then pass "bad scene $f"
    else fail "bad scene $f" "exit $rc; want '$want' in: $(cat "$TMP/err")"; fi
done

# --- runtime failure: a runaway state exits 1 and leaves no csv --------------------
expect_exit "runaway exits 1" 1 "$LEV" run scenes/freefall.yaml --set fan.thrust_coeff=1e10 --set input.volts=9 --csv "$TMP/r.csv"
expect_grep "runaway message has the time" "at t = " "$TMP/err"
[ ! -e "$TMP/r.csv" ] && pass "no csv after a runtime failure" || fail "no csv after a runtime failure"

# --- SIGINT: outputs hold the run so far, exit 130 -------------------------------
"$LEV" run scenes/wall_contact.yaml --set duration=100000 --csv "$TMP/sig.csv" 2>"$TMP/sigerr" &
pid=$!
sleep 1
kill -INT $pid
wait $pid; rc=$?
[ "$rc" -eq 130 ] && pass "SIGINT exits 130" || fail "SIGINT exit" "got $rc"
grep -q "interrupted" "$TMP/sigerr" && pass "SIGINT message" || fail "SIGINT message" "$(cat "$TMP/sigerr")"
[ "$(wc -l <"$TMP/sig.csv")" -gt 100 ] && head -n 1 "$TMP/sig.csv" | grep -q '^t,v' && pass "SIGINT leaves the csv so far" || fail "SIGINT csv"
tail -c 1 "$TMP/sig.csv" | od -c | grep -q '\\n' && pass "SIGINT csv ends with a whole row" || fail "SIGINT csv whole rows"

# --- output targets: a symbolic link's file is replaced (the link kept), a FIFO or
# --- /dev/null is written in place (not replaced by a file), a folder is refused
echo old >"$TMP/real.csv"; ln -s real.csv "$TMP/link.csv"
"$LEV" run scenes/freefall.yaml --csv "$TMP/link.csv" -q
[ -L "$TMP/link.csv" ] && head -n 1 "$TMP/real.csv" | grep -q '^t,v,' && pass "csv through a symbolic link" ||
    fail "csv through a symbolic link" "$(ls -la "$TMP")"
mkfifo "$TMP/fifo"; cat "$TMP/fifo" >"$TMP/fifo.out" &
"$LEV" run scenes/freefall.yaml --csv "$TMP/fifo" -q; wait
[ -p "$TMP/fifo" ] && [ "$(wc -l <"$TMP/fifo.out")" -eq 3002 ] && pass "csv into a FIFO, written in place" ||
    fail "csv into a FIFO" "$(ls -la "$TMP")"
"$LEV" run scenes/freefall.yaml --csv /dev/null -q && [ -c /dev/null ] && pass "csv to /dev/null leaves the device" ||
    fail "csv to /dev/null"
mkdir "$TMP/folder"
# a folder named as the CSV is a bad option (exit 2, before the run), as for every output kind
expect_exit "csv onto a folder is refused" 2 "$LEV" run scenes/freefall.yaml --csv "$TMP/folder"
expect_grep "folder message" "is a folder" "$TMP/err"
