# Hostile input, as a user could give it by mistake or on purpose: no hang, no
# abort, no clobbered input, outputs committed together, signals and pipes done
# right (docs/design.md, Interface contract).  Every case that could hang runs
# under timeout; existing files are compared byte for byte with a copy; no
# "*.tmp-*" may be left behind.
. tests/cli/lib.sh

# no_tmp NAME DIR: no temporary file left in DIR
no_tmp() {
    if find "$2" -name '*.tmp-*' | grep -q .; then fail "$1: no temporary left" "$(find "$2" -name '*.tmp-*')"
    else pass "$1: no temporary left"; fi
}
# same_bytes NAME FILE COPY
same_bytes() {
    if cmp -s "$2" "$3"; then pass "$1: $2 kept its bytes"; else fail "$1: $2 kept its bytes"; fi
}

# ---- 1. hangs --------------------------------------------------------------------
# A tiny csv_period once spun in the sampling loop (next += 1e-300 never passes t).
expect_exit "csv_period 1e-300 ends" 0 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.2 --set output.csv_period=1e-300 --csv "$TMP/p.csv"
# one row per step: 200 steps of 1 ms + the row at t = 0 + the header
n=$(wc -l <"$TMP/p.csv" 2>/dev/null || echo 0)
if [ "$n" -eq 202 ]; then pass "csv_period 1e-300: a row every step"; else fail "csv_period 1e-300: a row every step" "got $n lines"; fi
expect_exit "csv_period 1e-9 ends" 0 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.2 --set output.csv_period=1e-9 --csv "$TMP/p.csv"
# A setpoint far past the run: a double -> long overflow once looped forever.
expect_exit "setpoint at 1e16 s ends" 0 timeout -k 5 20 "$LEV" run scenes/pid_setpoints.yaml --quiet \
    --set duration=0.2 --set 'input.setpoints=[[0, 0.2], [1e16, 0.3]]'
expect_exit "setpoint at 1e300 s ends" 0 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.2 --set 'input.setpoints=[[0, 0.2], [1e300, 0.3]]'
# Deep flow nesting: quadratic inside libyaml (100k levels took > 20 s).
/usr/bin/python3 -c "print('duration: ' + '[' * 100000)" >"$TMP/deep.yaml"
expect_exit "100k nested [ in a file: exit 2" 2 timeout -k 5 10 "$LEV" run "$TMP/deep.yaml" --quiet
expect_grep "nested [ in a file: message" "deep.yaml:1: YAML nested deeper than 64 levels" "$TMP/err"
expect_exit "100k nested [ in --set: exit 2" 2 timeout -k 5 10 "$LEV" run scenes/default.yaml --quiet \
    --set "input.steps=$(/usr/bin/python3 -c "print('[' * 100000)")"
expect_grep "nested [ in --set: message" "--set input.steps: YAML nested deeper" "$TMP/err"
expect_exit "20k nested { in analyze: exit 2" 2 timeout -k 5 10 "$LEV" analyze scenes/default.yaml \
    --set "motor={a: $(/usr/bin/python3 -c "print('{a: ' * 20000)")"
# 64 levels are fine for the scanner; 65 are refused (the limit is stated)
/usr/bin/python3 -c "print('duration: ' + '[' * 63 + ']' * 63)" >"$TMP/d64.yaml"
expect_exit "64 levels: a type error, not a depth error" 2 timeout -k 5 10 "$LEV" run "$TMP/d64.yaml" --quiet
expect_grep "64 levels: message" "duration: must be a number" "$TMP/err"
# A flow list of more values than a scene can hold (16 MB of "1," took 1.2 GB).
/usr/bin/python3 -c "print('input: {type: steps, steps: [' + '1,' * 1100000 + ']}')" >"$TMP/wide.yaml"
expect_exit "1.1M values: exit 2" 2 timeout -k 5 20 "$LEV" run "$TMP/wide.yaml" --quiet
expect_grep "1.1M values: message" "more than 1000000 YAML values" "$TMP/err"
# An endless FIFO as input.file: refused at the row limit, not read forever.
mkfifo "$TMP/fifo"
printf 'input: {type: csv, file: fifo}\nduration: 0.1\n' >"$TMP/fifo.yaml"
( /usr/bin/python3 -c "
import sys
try:
    while True: sys.stdout.write('0,1\n' * 4096)
except BrokenPipeError: pass" >"$TMP/fifo" 2>/dev/null & )
expect_exit "endless FIFO input.file: exit 2" 2 timeout -k 5 60 "$LEV" run "$TMP/fifo.yaml" --quiet
expect_grep "endless FIFO: message" "more than 10000000 rows" "$TMP/err"

# ---- 2. GSL aborts ------------------------------------------------------------------
# Values the table accepts that GSL cannot compute with: GSL's default handler
# called abort() (exit 134); now a scene error, exit 2, with a message.
expect_exit "LQR weights 1e308: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set 'input.q=[1e308, 1e308, 1e308, 1e308]'
expect_grep "LQR weights 1e308: message" "cannot design with these values" "$TMP/err"
expect_exit "LQR weights 1e308 (5): exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set 'input.q=[1e308, 1e308, 1e308, 1e308, 1e308]'
expect_exit "sample period 1e300: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set input.sample_period=1e300
expect_grep "sample period 1e300: message" "cannot discretize" "$TMP/err"
expect_exit "friction 1e308: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set motor.viscous_friction=1e308
for s in motor.viscous_friction=1e308 fan.thrust_coeff=1e308 motor.k=1e308 motor.resistance=1e308; do
    expect_exit "analyze $s: exit 2" 2 timeout -k 5 20 "$LEV" analyze scenes/default.yaml --set "$s"
    expect_grep "analyze $s: message" "cannot analyze with these values" "$TMP/err"
done

# ---- 7. strings with NUL --------------------------------------------------------------
printf 'duration: 0.1\n"duration\\0evil": 3\n' >"$TMP/nulkey.yaml"
expect_exit "NUL in a key: exit 2" 2 "$LEV" run "$TMP/nulkey.yaml" --quiet
expect_grep "NUL in a key: message" "nulkey.yaml:2: a string with a NUL character" "$TMP/err"
printf 'preset: "paper\\0junk"\nduration: 0.1\n' >"$TMP/nulval.yaml"
expect_exit "NUL in a value: exit 2" 2 "$LEV" run "$TMP/nulval.yaml" --quiet
expect_grep "NUL in a value: message" "nulval.yaml:1: a string with a NUL character" "$TMP/err"
expect_exit "NUL in --set: exit 2" 2 "$LEV" run scenes/default.yaml --quiet --set 'input.type="steps\0x"'
expect_grep "NUL in --set: message" "--set input.type: a string with a NUL character" "$TMP/err"
expect_exit "NUL in a path: exit 2" 2 "$LEV" run scenes/default.yaml --quiet \
    --set input.type=csv --set 'input.file="/etc/passwd\0.csv"'

# ---- 8. values accepted that could only fail later ----------------------------------
expect_exit "render.fps 1e-300 refused" 2 "$LEV" run scenes/default.yaml --quiet --set render.fps=1e-300
expect_grep "render.fps 1e-300: message" "render.fps: must be in \[0.1, 1000\]" "$TMP/err"
expect_exit "tube.length 1000 refused" 2 "$LEV" run scenes/default.yaml --quiet --set tube.length=1000
expect_grep "tube.length 1000: message" "tube.length: must be > 0 and <= 100" "$TMP/err"
expect_exit "thrust 1e-320 with hover refused" 2 "$LEV" run scenes/hover.yaml --quiet \
    --set fan.thrust_coeff=1e-320
expect_grep "thrust 1e-320: message" "hover is not finite with these values" "$TMP/err"
# 8192 x 8192 at 4x MSAA took 5.4 GB: refused before any pixel is allocated
expect_exit "8192x8192 4x MSAA refused" 2 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.01 --set render.width=8192 --set render.height=8192 --set render.msaa=4 \
    --snapshot "0=$TMP/big.png"
expect_grep "pixel limit: message" "more than 33554432" "$TMP/err"
[ -e "$TMP/big.png" ] && fail "pixel limit: no snapshot" || pass "pixel limit: no snapshot"
# motor.viscous_friction 0 is documented as valid: run and analyze agree
expect_exit "viscous_friction 0: run" 0 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.2 --set motor.viscous_friction=0
expect_exit "viscous_friction 0: analyze" 0 timeout -k 5 20 "$LEV" analyze scenes/default.yaml \
    --set motor.viscous_friction=0
# an unknown YAML tag is refused, not ignored
printf 'duration: !!python/object:os.system 0.1\n' >"$TMP/tag.yaml"
expect_exit "YAML tag refused" 2 "$LEV" run "$TMP/tag.yaml" --quiet
expect_grep "YAML tag: message" "tag.yaml:1: YAML tag 'tag:yaml.org,2002:python/object:os.system' is not allowed" "$TMP/err"
printf 'duration: !!float 0.1\n' >"$TMP/tag2.yaml"
expect_exit "standard YAML tag refused too" 2 "$LEV" run "$TMP/tag2.yaml" --quiet
