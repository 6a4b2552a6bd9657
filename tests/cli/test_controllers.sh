# Your own controller: C plugins (input.type plugin) and external processes
# (input.type external), end to end through `levitator run`.  Every run that
# could hang is under `timeout`.
. tests/cli/lib.sh
B=$(dirname "$LEV")
EX=$B/examples/controllers
ECHO=$EX/echo_controller
PY=/usr/bin/python3
ROOT=$(pwd)

if [ ! -x "$ECHO" ] || [ ! -f "$EX/pid_plugin.so" ]; then
    fail examples_built "$EX: run make examples (make test builds them)"
    exit 0
fi

# rows_whole FILE: every row has the header's number of fields, and the file
# ends with a newline (no row cut in the middle)
rows_whole() {
    [ -s "$1" ] && [ "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n' ] &&
        awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$1"
}
# held NAME CSV: after settling (t in [14, 16) and [22, 24], 6 s after each
# setpoint step of 0.2 -> 0.5 -> 0.3 m) the height is within 5 mm of the setpoint
held() {
    if awk -F, 'NR > 1 && (($1 >= 14 && $1 < 16) || $1 >= 22) {
                    n++; e = $5 - $13; if (e < 0) e = -e; if (e > m) m = e }
                END { printf "max |y - setpoint| = %.2f mm over %d samples\n", m * 1e3, n > "/dev/stderr";
                      exit !(n > 300 && m < 0.005) }' "$2" 2>"$TMP/held"; then
        pass "$1"; else fail "$1" "$(cat "$TMP/held")"; fi
}

# --- the examples hold the setpoints (noisy, quantized sensor) ------------------
expect_exit plugin_pid_runs 0 timeout 60 "$LEV" run examples/controllers/pid_plugin.yaml --csv "$TMP/plugin.csv"
held plugin_pid_holds_setpoints_5mm "$TMP/plugin.csv"
expect_grep plugin_metrics_summary 'control: step 2 at 16.000 s: 0.5000 -> 0.3000 m: rise' "$TMP/err"
if head -n 1 "$TMP/plugin.csv" | grep -q ',setpoint,y_meas,u,'; then pass plugin_csv_columns;
else fail plugin_csv_columns "$(head -n 1 "$TMP/plugin.csv")"; fi

expect_exit external_pid_runs 0 timeout 120 "$LEV" run examples/controllers/pid_external.yaml --csv "$TMP/external.csv"
held external_pid_holds_setpoints_5mm "$TMP/external.csv"

# --- the same law as the built-in PID gives the same run ---------------------------
# scenes/pid_setpoints.yaml has the gains, the sensor and the seed of both
# examples.  The sampler (sensor noise, quantization, the sample clock) is one
# code for all three, and the plugin (C, -ffp-contract=off), the Python
# controller (IEEE doubles, no fused multiply-add) and the built-in do the same
# operations in the same order on the same doubles (the gains reach them as
# %.17g text, which reads back exactly): so the runs agree to the last bit, and
# the CSV files are the same bytes.
expect_exit builtin_pid_runs 0 "$LEV" run scenes/pid_setpoints.yaml --csv "$TMP/builtin.csv"
if cmp -s "$TMP/builtin.csv" "$TMP/plugin.csv"; then pass plugin_equals_builtin_pid;
else fail plugin_equals_builtin_pid "$(cmp "$TMP/builtin.csv" "$TMP/plugin.csv")"; fi
if cmp -s "$TMP/builtin.csv" "$TMP/external.csv"; then pass external_equals_builtin_pid;
else fail external_equals_builtin_pid "$(cmp "$TMP/builtin.csv" "$TMP/external.csv")"; fi
# ...and a different gain does not (the comparison can fail)
timeout 60 "$LEV" run examples/controllers/pid_plugin.yaml --quiet --csv "$TMP/plugin2.csv" \
    --set 'input.params={kp: 3.15, ki: 1.68, kd: 1.86, tf: 0.005, u0: 3.207529380855116, v_max: 9}' 2>/dev/null
if ! cmp -s "$TMP/builtin.csv" "$TMP/plugin2.csv"; then pass plugin_other_gain_differs;
else fail plugin_other_gain_differs; fi

# --- plugin failures: exit 2 before any output, the key and the reason named ------
for v in NULL_CREATE NAN_STEP NO_SYMBOL BAD_ABI OK; do
    cc -shared -fPIC -Iinclude -D$v -o "$TMP/$v.so" tests/controllers/bad_plugin.c || fail "build_$v"
done
cat >"$TMP/plug.yaml" <<EOF
duration: 1.0
initial: {y: 0.2, omega: hover, i_a: hover}
input: {type: plugin, library: OK.so, params: {kp: 1.5, ki: 1.0}, setpoints: [[0, 0.2]]}
EOF
expect_exit plugin_ok 0 "$LEV" run "$TMP/plug.yaml" --csv "$TMP/ok.csv" --quiet
expect_exit plugin_missing_library 2 "$LEV" run "$TMP/plug.yaml" --set input.library="$TMP/none.so" --csv "$TMP/m.csv"
expect_grep plugin_missing_library_message "input.library: cannot load $TMP/none.so: no such file" "$TMP/err"
expect_exit plugin_missing_symbol 2 "$LEV" run "$TMP/plug.yaml" --set input.library="$TMP/NO_SYMBOL.so" --csv "$TMP/m.csv"
expect_grep plugin_missing_symbol_message 'input.library: .*does not export lev_controller_plugin: .*undefined symbol' "$TMP/err"
expect_exit plugin_bad_abi 2 "$LEV" run "$TMP/plug.yaml" --set input.library="$TMP/BAD_ABI.so" --csv "$TMP/m.csv"
expect_grep plugin_bad_abi_message 'input.library: .*plugin ABI 99, this levitator speaks ABI 1' "$TMP/err"
expect_exit plugin_null_create 2 "$LEV" run "$TMP/plug.yaml" --set input.library="$TMP/NULL_CREATE.so" --csv "$TMP/m.csv"
# input.params reaches create as "kp=1.5 ki=1": scene order, one space, %.17g
expect_grep plugin_null_create_message "input.params: .*refused to create the controller: refused params 'kp=1.5 ki=1'" "$TMP/err"
if [ ! -e "$TMP/m.csv" ]; then pass plugin_errors_write_nothing; else fail plugin_errors_write_nothing; fi
expect_exit plugin_needs_library 2 "$LEV" run "$TMP/plug.yaml" --set input.type=plugin --set 'input.params={a: x}'
expect_grep plugin_params_numbers 'input.params: a: must be a finite number' "$TMP/err"
# NaN from step: exit 1 with the time; the rows up to there are kept whole
expect_exit plugin_nan 1 "$LEV" run "$TMP/plug.yaml" --set input.library="$TMP/NAN_STEP.so" --csv "$TMP/nan.csv"
expect_grep plugin_nan_message 'step returned nan at t = 0.500000 s' "$TMP/err"
last=$(tail -n 1 "$TMP/nan.csv" | cut -d, -f1)
if rows_whole "$TMP/nan.csv" && [ "$last" = "0.4990000" ]; then pass plugin_nan_csv_whole;
else fail plugin_nan_csv_whole "last t $last"; fi

# --- external failures: exit 1 naming the command, CSV whole, child gone ---------
cat >"$TMP/ext.yaml" <<EOF
duration: 1.0
initial: {y: 0.2, omega: hover, i_a: hover}
input: {type: external, command: [$ROOT/$ECHO], setpoints: [[0, 0.2]], timeout: 0.5}
EOF
mkdir -p "$TMP/runs"
expect_exit external_echo 0 timeout 30 "$LEV" run "$TMP/ext.yaml" --csv "$TMP/runs/echo.csv" --quiet
external_case() {   # NAME MODE MESSAGE
    rm -f "$TMP/runs/x.csv"
    expect_exit "external_$1" 1 timeout 30 "$LEV" run "$TMP/ext.yaml" --set "input.command=[$ROOT/$ECHO, '3.2', $2]" --csv "$TMP/runs/x.csv"
    expect_grep "external_$1_message" "input.command: '$ROOT/$ECHO 3.2 $2' $3" "$TMP/err"
    if rows_whole "$TMP/runs/x.csv"; then pass "external_$1_csv_whole"; else fail "external_$1_csv_whole"; fi
    if [ "$(ls -A "$TMP/runs" | grep -v -x -e echo.csv -e x.csv)" = "" ]; then pass "external_$1_no_temp_files";
    else fail "external_$1_no_temp_files" "$(ls -A "$TMP/runs")"; fi
}
external_case dies 20 'exited with status 3 at t = 0.200000 s'
external_case garbage garbage "answered 'oops' at t = 0.100000 s, not a finite voltage"
external_case silent silent 'did not answer within input.timeout = 0.5 s at t = 0.100000 s'
# one rule for a failing controller: on its first sample (t = 0)
# as later, exit 1 naming it, the CSV and events kept (their headers: no
# sample was made); one that cannot start is a bad scene (exit 2, nothing)
rm -f "$TMP/runs/first.csv" "$TMP/runs/first.ev"
expect_exit external_first_sample 1 timeout 30 "$LEV" run "$TMP/ext.yaml" --set 'input.command=[sh, -c, "read h; read s; exit 3"]' --csv "$TMP/runs/first.csv" --events "$TMP/runs/first.ev"
expect_grep external_first_sample_message "exited with status 3 at t = 0.000000 s" "$TMP/err"
if head -n 1 "$TMP/runs/first.csv" 2>/dev/null | grep -q '^t,v,' && head -n 1 "$TMP/runs/first.ev" | grep -q '^start,end,'; then
    pass external_first_sample_outputs_kept; else fail external_first_sample_outputs_kept "$(ls -A "$TMP/runs")"; fi
rm -f "$TMP/runs/first.csv" "$TMP/runs/first.ev"
expect_exit external_cannot_start 2 timeout 30 "$LEV" run "$TMP/ext.yaml" --set 'input.command=[no-such-controller-xyz]' --csv "$TMP/runs/nostart.csv"
[ ! -e "$TMP/runs/nostart.csv" ] && pass external_cannot_start_nothing_written || fail external_cannot_start_nothing_written
# a controller that answers without reading its stdin: its second line comes
# before the next sample, and is refused instead of being read as the next
# answer (once the pipe would be full, 64 KiB, the write would time out
# instead of hanging)
# (its lines may come before the first sample: it fails then on its first
# sample, which is the same rule: exit 1, the rows up to there)
timeout 30 "$LEV" run "$TMP/ext.yaml" --set duration=100 --set 'input.command=[yes, "3.2"]' --csv "$TMP/runs/yes.csv" 2>"$TMP/err"
rc=$?
if [ "$rc" -eq 1 ]; then pass external_never_reads; else fail external_never_reads "exit $rc" "$(head -c 300 "$TMP/err")"; fi
expect_grep external_never_reads_message "input.command: 'yes 3.2' \(sent more than one line for the sample before t = \|wrote before the first sample\)" "$TMP/err"
if [ "$rc" -eq 1 ] && rows_whole "$TMP/runs/yes.csv"; then pass external_never_reads_csv_whole; else fail external_never_reads_csv_whole "exit $rc"; fi
rm -f "$TMP/runs/yes.csv"
sleep 0.2
if ! pgrep -f "$ROOT/$ECHO" >/dev/null; then pass external_children_gone;
else fail external_children_gone "$(pgrep -af "$ROOT/$ECHO")"; fi
expect_exit external_not_found 2 "$LEV" run "$TMP/ext.yaml" --set "input.command=[$TMP/no-such-program]" --csv "$TMP/nf.csv"
expect_grep external_not_found_message "input.command: cannot start '$TMP/no-such-program': No such file or directory" "$TMP/err"
expect_exit external_needs_command 2 "$LEV" run "$TMP/plug.yaml" --set input.type=external
expect_grep external_needs_command_message 'input.type external needs input.command' "$TMP/err"
# the command runs in the scene's folder: a relative script name works from anywhere
cp examples/controllers/pid.py "$TMP/ctrl.py"
expect_exit external_cwd_scene_folder 0 timeout 60 sh -c "cd / && '$ROOT/$LEV' run '$TMP/ext.yaml' --quiet --set 'input.command=[$PY, ctrl.py, kp=3, u0=3.2]' --set input.timeout=5"

# SIGINT mid-run: exit 130, the CSV holds whole rows, the controller is ended
rm -f "$TMP/runs/int.csv"
timeout 60 "$LEV" run "$TMP/ext.yaml" --set duration=10000 --quiet --csv "$TMP/runs/int.csv" 2>"$TMP/int.err" &
lpid=$!
sleep 1
kill -INT "$lpid"
wait "$lpid"; rc=$?
if [ "$rc" -eq 130 ]; then pass external_sigint_exit_130; else fail external_sigint_exit_130 "exit $rc" "$(cat "$TMP/int.err")"; fi
if rows_whole "$TMP/runs/int.csv" && [ "$(wc -l < "$TMP/runs/int.csv")" -gt 100 ]; then pass external_sigint_csv_whole;
else fail external_sigint_csv_whole; fi
sleep 0.3
if ! pgrep -f "$ROOT/$ECHO" >/dev/null; then pass external_sigint_child_ended;
else fail external_sigint_child_ended "$(pgrep -af "$ROOT/$ECHO")"; fi
if [ "$(ls -A "$TMP/runs" | grep -v -x -e echo.csv -e x.csv -e int.csv)" = "" ]; then pass external_sigint_no_temp_files;
else fail external_sigint_no_temp_files "$(ls -A "$TMP/runs")"; fi
