#!/bin/sh
# levitator fit --out on scenes whose layout the calibrated scene cannot
# follow: a fitted key's value is a YAML anchor that an alias elsewhere
# refers to (the calibrated scene cannot change one of them alone), for one
# key and for two keys sharing the node (the second edit of one node wrote
# past the text's copy and crashed); a key to insert into a section indented
# wider than an inserted line can hold (the line was cut to its indentation,
# the key lost, and the comment written past the line's buffer).  Each is
# refused: exit 1, the key named, nothing written, no temporary file left.
# An anchor no alias uses is an ordinary value or section (a key added to an
# anchored flow section goes inside its brace, not into the anchor's name).
. "$(dirname "$0")/lib.sh"
D=$(cd "$(dirname "$0")" && pwd)
FIT="timeout 120 $LEV fit"

cat > "$TMP/truth.yaml" <<'Y'
preset: paper
duration: 2.0
dt: 0.001
output: {csv_period: 0.025}
input: {type: pulse_train, base: 3.0, start: 0.5, train: [[0.5, 3.6], [0.5, 2.9]]}
Y
$LEV run "$TMP/truth.yaml" --csv "$TMP/truth.csv" --quiet
python3 "$D/fit_synth.py" "$TMP/truth.csv" "$TMP/p1" --noise 0.0005 --quant 0.001 --seed 3
# a long number, so that a second edit of the node reaches past the text
cat > "$TMP/start.yaml" <<'Y'
preset: paper
dt: 0.001
input: {type: pulse_train, base: 3.0, start: 0.5, train: [[0.5, 3.6], [0.5, 2.9]]}
duration: 2.0
sphere:
  drag_coeff: &r 0.01572130000000000000000000000000000000000000000000000000000000000000000000
motor:
  inductance: *r
Y
mkdir "$TMP/o"
for keys in sphere.drag_coeff,motor.inductance motor.inductance sphere.drag_coeff; do
    expect_exit "$keys: --out refused (exit 1)" 1 $FIT "$TMP/start.yaml" --log "$TMP/p1.yaml" \
        --fit "$keys" --out "$TMP/o/cal.yaml" --max-iter 1 --starts 1
    expect_grep "$keys: the message names the alias" "an anchor and its alias" "$TMP/err"
    if [ -z "$(ls -A "$TMP/o")" ]; then pass "$keys: nothing written"
    else fail "$keys: files left" "$(ls -A "$TMP/o")"; fi
done
# an anchor no alias refers to is an ordinary value: fitted and written
sed 's/\*r/0.001/' "$TMP/start.yaml" > "$TMP/plain.yaml"
expect_exit "unused anchor: fitted, --out written (exit 0)" 0 $FIT "$TMP/plain.yaml" \
    --log "$TMP/p1.yaml" --fit sphere.drag_coeff --out "$TMP/o/cal.yaml" --starts 1
if [ -s "$TMP/o/cal.yaml" ] && $LEV run "$TMP/o/cal.yaml" --quiet --csv /dev/null 2>"$TMP/err"; then
    pass "unused anchor: the calibrated scene loads"
else
    fail "unused anchor: calibrated scene" "$(cat "$TMP/err")"
fi

# a section indented 3000 columns: a fitted key it does not write (sphere.radius)
python3 - "$TMP/wide.yaml" <<'P'
import sys
open(sys.argv[1], "w").write("preset: paper\ndt: 0.001\nduration: 2.0\n"
    "input: {type: pulse_train, base: 3.0, start: 0.5, train: [[0.5, 3.6], [0.5, 2.9]]}\n"
    "sphere:\n" + " " * 3000 + "drag_coeff: 0.0157213\n")
P
rm -f "$TMP/o/"*
expect_exit "wide section: --out refused (exit 1)" 1 $FIT "$TMP/wide.yaml" --log "$TMP/p1.yaml" \
    --fit sphere.radius --out "$TMP/o/cal.yaml" --max-iter 1 --starts 1
expect_grep "wide section: the message names the key" "sphere.radius: its section" "$TMP/err"
if [ -z "$(ls -A "$TMP/o")" ]; then pass "wide section: nothing written"
else fail "wide section: files left" "$(ls -A "$TMP/o")"; fi

# a flow section with an anchor no alias uses: the key goes inside its brace
# (the section's node starts at the anchor, not at the brace)
sed 's/^sphere:.*/sphere: \&s {drag_coeff: 0.0157213}/; /^ *drag_coeff/d' "$TMP/wide.yaml" > "$TMP/flow.yaml"
rm -f "$TMP/o/"*
# (exit 1 is a fit that did not converge, its outputs written all the same)
$FIT "$TMP/flow.yaml" --log "$TMP/p1.yaml" --fit sphere.radius --out "$TMP/o/cal.yaml" \
    --max-iter 1 --starts 1 >"$TMP/out" 2>"$TMP/err"
if [ -s "$TMP/o/cal.yaml" ] && $LEV run "$TMP/o/cal.yaml" --quiet --csv /dev/null 2>>"$TMP/err"; then
    pass "anchored flow section: --out written and loads"
else
    fail "anchored flow section: no calibrated scene" "$(cat "$TMP/err")"
fi
expect_grep "anchored flow section: the key inside the brace" "^sphere: &s {radius: " "$TMP/o/cal.yaml"
