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

# ---- hangs --------------------------------------------------------------------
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

# ---- GSL aborts ------------------------------------------------------------------
# Values the table accepts that GSL cannot compute with: GSL's default handler
# called abort() (exit 134); now a scene error, exit 2, with a message.
expect_exit "LQR weights 1e308: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set 'input.q=[1e308, 1e308, 1e308, 1e308]'
# (now out of the range that keeps every design well conditioned: q <= 1e12)
expect_grep "LQR weights 1e308: message" "input.q: element 1 must be in \[0, 1e+12\]" "$TMP/err"
expect_exit "LQR weights 1e308 (5): exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set 'input.q=[1e308, 1e308, 1e308, 1e308, 1e308]'
expect_exit "sample period 1e300: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set input.sample_period=1e300
expect_grep "sample period 1e300: message" "input.sample_period: must be > 0 and <= 1" "$TMP/err"
expect_exit "friction 1e308: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set motor.viscous_friction=1e308
expect_grep "friction 1e308: message" "hover: the equilibrium is not finite" "$TMP/err"
expect_exit "inductance 1e-300: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet \
    --set duration=0.1 --set motor.inductance=1e-300
expect_grep "inductance 1e-300: message" "cannot be advanced exactly" "$TMP/err"
# observer poles at 1e308 times the controller's: GSL's eigenvalue iteration
# once aborted (exit 134); now a deadbeat observer, or a message
timeout -k 5 20 "$LEV" run scenes/lqr_setpoints.yaml --quiet --set duration=0.1 \
    --set input.observer_speed=1e308 >/dev/null 2>"$TMP/err"; rc=$?
if [ "$rc" -eq 0 ] || { [ "$rc" -eq 2 ] && [ -s "$TMP/err" ]; }; then pass "observer_speed 1e308: no abort"
else fail "observer_speed 1e308: no abort" "exit $rc" "$(head -c 300 "$TMP/err")"; fi
for s in motor.viscous_friction=1e308 fan.thrust_coeff=1e308 motor.k=1e308 motor.resistance=1e308; do
    expect_exit "analyze $s: exit 2" 2 timeout -k 5 20 "$LEV" analyze scenes/default.yaml --set "$s"
    expect_grep "analyze $s: message" "cannot analyze with these values" "$TMP/err"
done

# ---- strings with NUL --------------------------------------------------------------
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

# ---- values accepted that could only fail later ----------------------------------
expect_exit "render.fps 1e-300 refused" 2 "$LEV" run scenes/default.yaml --quiet --set render.fps=1e-300
expect_grep "render.fps 1e-300: message" "render.fps: must be in \[0.1, 1000\]" "$TMP/err"
expect_exit "tube.length 1000 refused" 2 "$LEV" run scenes/default.yaml --quiet --set tube.length=1000
expect_grep "tube.length 1000: message" "tube.length: must be > 0 and <= 100" "$TMP/err"
expect_exit "thrust 1e-320 with hover refused" 2 "$LEV" run scenes/hover.yaml --quiet \
    --set fan.thrust_coeff=1e-320
expect_grep "thrust 1e-320: message" "hover: the equilibrium is not finite" "$TMP/err"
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

# ---- outputs that are inputs or each other ----------------------------------------
D="$TMP/id"; mkdir -p "$D"
cp scenes/default.yaml "$D/scene.yaml"; cp "$D/scene.yaml" "$D/scene.copy"
printf 't,v\n0,3.8\n1,3.9\n' >"$D/in.csv"; cp "$D/in.csv" "$D/in.copy"
printf 'input: {type: csv, file: in.csv}\nduration: 0.1\n' >"$D/csvscene.yaml"; cp "$D/csvscene.yaml" "$D/csvscene.copy"
ln -s scene.yaml "$D/link.yaml"; ln "$D/scene.yaml" "$D/hard.yaml"
# id_case NAME CMD...: exit 2, the message, the scene and the CSV keep their bytes, nothing new
id_case() {
    name=$1; shift
    ls "$D" >"$TMP/before"
    expect_exit "$name: exit 2" 2 timeout -k 5 20 "$@"
    expect_grep "$name: message" "is also\|name the same file" "$TMP/err"
    ls "$D" >"$TMP/after"
    if cmp -s "$TMP/before" "$TMP/after" && cmp -s "$D/scene.yaml" "$D/scene.copy" &&
       cmp -s "$D/in.csv" "$D/in.copy" && cmp -s "$D/csvscene.yaml" "$D/csvscene.copy"; then
        pass "$name: nothing written"
    else fail "$name: nothing written" "$(ls "$D")"; fi
}
id_case "--csv is the scene (./)"        "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --csv "$D/./scene.yaml"
id_case "--events is the scene (symlink)" "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --events "$D/link.yaml"
id_case "--csv is the scene (hard link)" "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --csv "$D/hard.yaml"
id_case "--csv is input.file"            "$LEV" run "$D/csvscene.yaml" --quiet --csv "$D/../id/in.csv"
id_case "--snapshot is input.file"       "$LEV" run "$D/csvscene.yaml" --quiet --snapshot "0=$D/in.csv"
id_case "--video is the scene"           "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --video "$D/link.yaml"
id_case "--summary is the scene"         "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --summary "$D//scene.yaml"
id_case "--csv and --events, new file"   "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --csv "$D/new.csv" --events "$D/./new.csv"
id_case "--csv and --snapshot"           "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --csv "$D/o.png" --snapshot "0=$D/../id/o.png"
id_case "two snapshots, one file"        "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --snapshot "0=$D/s.png" --snapshot "0.05=$D/./s.png"
id_case "--frames D --csv D"             "$LEV" run "$D/scene.yaml" --quiet --set duration=0.1 --frames "$D/F" --csv "$D/F"
id_case "plot --out is an input"         "$LEV" plot "$D/in.csv" --out "$D/./in.csv"
id_case "analyze --bode is the scene"    "$LEV" analyze "$D/scene.yaml" --bode "$D/link.yaml"
id_case "analyze --bode and --rlocus"    "$LEV" analyze "$D/scene.yaml" --bode "$D/p.png" --rlocus "$D/./p.png"
id_case "identify --plot is the data"    "$LEV" identify "$D/in.csv" --plot "$D/in.csv"
id_case "identify --plot and --spinup"   "$LEV" identify --plot "$D/q.png" --spinup "$D/./q.png"
printf 'x' >"$D/a.png"
id_case "imgdiff --diff is an input"     "$LEV" imgdiff "$D/a.png" "$D/a.png" --diff "$D/./a.png"
rm -f "$D/a.png"
# devices are written in place and never clash
expect_exit "--csv /dev/null --events /dev/null" 0 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.1 --csv /dev/null --events /dev/null

# ---- a failed run leaves every existing output as it was ------------------------------
W="$TMP/fail"; mkdir -p "$W"
printf 'old csv\n' >"$W/c.csv"; printf 'old events\n' >"$W/e.csv"
cp "$W/c.csv" "$TMP/c.copy"; cp "$W/e.csv" "$TMP/e.copy"
# the file-size limit hit by the CSV at about 200 kB: EFBIG (SIGXFSZ ignored), exit 1
( ulimit -f 200; timeout -k 5 30 "$LEV" run scenes/default.yaml --quiet --set duration=5 \
    --csv "$W/c.csv" --events "$W/e.csv" >"$TMP/out" 2>"$TMP/err"; echo $? >"$TMP/rc" )
rc=$(cat "$TMP/rc")
[ "$rc" -eq 1 ] && pass "ulimit -f: exit 1" || fail "ulimit -f: exit 1" "got $rc" "$(cat "$TMP/err")"
expect_grep "ulimit -f: message" "write failed: File too large" "$TMP/err"
same_bytes "ulimit -f" "$W/c.csv" "$TMP/c.copy"
same_bytes "ulimit -f" "$W/e.csv" "$TMP/e.copy"
no_tmp "ulimit -f" "$W"
# the events file is kept when the CSV fails at its last write (/dev/full)
expect_exit "CSV on /dev/full: exit 1" 1 timeout -k 5 30 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.3 --csv /dev/full --events "$W/e.csv"
same_bytes "CSV on /dev/full" "$W/e.csv" "$TMP/e.copy"
no_tmp "CSV on /dev/full" "$W"

# ---- standard streams and pipes ------------------------------------------------------
P="$TMP/pipe"; mkdir -p "$P"
# stdout closed: fd 1 is /dev/null, not the next output (rows once landed in the events file)
timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet --set duration=0.2 --csv - --events "$P/e.csv" >&-
rc=$?
[ "$rc" -eq 0 ] && pass "stdout closed: exit 0" || fail "stdout closed: exit 0" "got $rc"
if head -n 1 "$P/e.csv" | grep -q '^start,end,kind' && ! grep -q '^t,v,i_a' "$P/e.csv"; then
    pass "stdout closed: the events file holds events only"
else fail "stdout closed: the events file holds events only" "$(head -c 300 "$P/e.csv")"; fi
timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet --set duration=0.2 --csv - --events "$P/e2.csv" <&- 2>&- >/dev/null
[ $? -eq 0 ] && pass "stdin and stderr closed: exit 0" || fail "stdin and stderr closed: exit 0"
# a reader that goes away: EPIPE is a runtime failure with a message, not a silent SIGPIPE
rc=$(timeout -k 5 30 sh -c "\"$LEV\" run scenes/default.yaml --quiet --set duration=5 --csv - --events \"$P/e3.csv\" 2>\"$TMP/err\"; echo \$? >\"$TMP/rc\"" | head -n 1 >/dev/null; cat "$TMP/rc")
[ "$rc" -eq 1 ] && pass "closed pipe: exit 1" || fail "closed pipe: exit 1" "got $rc"
expect_grep "closed pipe: message" "stdout: write failed: Broken pipe" "$TMP/err"
[ -e "$P/e3.csv" ] && fail "closed pipe: events not committed" || pass "closed pipe: events not committed"
no_tmp "closed pipe" "$P"
# SIGTERM while blocked on a slow reader: the write goes on (SA_RESTART), the run stops at
# the next step and commits: exit 143, the events file whole, the CSV rows whole
mkfifo "$P/slow"
( exec 3<"$P/slow"; sleep 3; cat <&3 >"$P/slow.out" ) &
reader=$!
timeout -k 5 60 "$LEV" run scenes/default.yaml --quiet --set duration=600 --csv - --events "$P/e4.csv" \
    >"$P/slow" 2>"$TMP/err" &
lev=$!
sleep 1.5
kill -TERM "$lev"
wait "$lev"; rc=$?
wait "$reader"
[ "$rc" -eq 143 ] && pass "SIGTERM on a slow reader: exit 143" || fail "SIGTERM on a slow reader: exit 143" "got $rc" "$(cat "$TMP/err")"
if [ -s "$P/e4.csv" ] && head -n 1 "$P/e4.csv" | grep -q '^start,end,kind'; then pass "SIGTERM on a slow reader: events committed"
else fail "SIGTERM on a slow reader: events committed"; fi
if [ "$(tail -c 1 "$P/slow.out" | od -An -c | tr -d ' ')" = '\n' ] && [ "$(wc -l <"$P/slow.out")" -gt 100 ]; then
    pass "SIGTERM on a slow reader: whole CSV rows"
else fail "SIGTERM on a slow reader: whole CSV rows" "$(wc -l <"$P/slow.out") lines"; fi
no_tmp "SIGTERM on a slow reader" "$P"

# ---- smaller ones -----------------------------------------------------------------------
# a missing or read-only folder, an empty name, a folder or a device as a snapshot:
# a usage error (exit 2) before the run, for every output kind
for opt in --csv --events --video --summary; do
    expect_exit "$opt in a missing folder: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
        --set duration=0.1 "$opt" "$TMP/no/such/out"
    expect_exit "$opt empty: exit 2" 2 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
        --set duration=0.1 "$opt" ""
done
expect_exit "--snapshot in a missing folder: exit 2" 2 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.1 --snapshot "0=$TMP/no/such/s.png"
expect_exit "--snapshot is a folder: exit 2" 2 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.1 --snapshot "0=$TMP"
expect_exit "--snapshot is a device: exit 2" 2 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.1 --snapshot "0=/dev/null"
if [ "$(id -u)" -ne 0 ]; then
    R="$TMP/ro"; mkdir -p "$R"; chmod 555 "$R"
    expect_exit "--csv in a read-only folder: exit 2" 2 "$LEV" run scenes/default.yaml --quiet \
        --set duration=0.1 --csv "$R/c.csv"
    chmod 755 "$R"
fi
# a 250-character name is valid: the temporary's suffix must not overflow NAME_MAX
long=$(/usr/bin/python3 -c "print('n' * 246)")
L="$TMP/long"; mkdir -p "$L"
expect_exit "250-character --csv name" 0 timeout -k 5 20 "$LEV" run scenes/default.yaml --quiet \
    --set duration=0.1 --csv "$L/$long.csv" --snapshot "0=$L/$long.png"
[ -s "$L/$long.csv" ] && [ -s "$L/$long.png" ] && pass "250-character names written" || fail "250-character names written"
no_tmp "250-character names" "$L"
# --frames D --csv D (both new): refused before anything, D not created
expect_exit "--frames D --csv D" 2 "$LEV" run scenes/default.yaml --quiet --set duration=0.1 \
    --frames "$TMP/FD" --csv "$TMP/FD"
[ -e "$TMP/FD" ] && fail "--frames D --csv D: no D" || pass "--frames D --csv D: no D"
