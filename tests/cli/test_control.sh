# Closed-loop runs from the command line.
. tests/cli/lib.sh

expect_exit pid_runs 0 "$LEV" run scenes/pid_setpoints.yaml --csv "$TMP/pid.csv"
if head -n 1 "$TMP/pid.csv" | grep -q '^t,v,i_a,omega,y,vy,.*setpoint,y_meas,u,xhat_i_a,xhat_omega,xhat_y,xhat_vy'; then
    pass pid_csv_columns; else fail pid_csv_columns "$(head -n 1 "$TMP/pid.csv")"; fi
expect_grep pid_summary_per_step 'control: step 2 at 16.000 s: 0.5000 -> 0.3000 m: rise' "$TMP/err"

expect_exit lqr_runs 0 "$LEV" run scenes/lqr_setpoints.yaml --csv "$TMP/lqr.csv"
# the observer's estimate is in the CSV: finite numbers in xhat_y
if awk -F, 'NR > 1 && $18 == "nan" { bad = 1 } END { exit bad }' "$TMP/lqr.csv"; then
    pass lqr_xhat_finite; else fail lqr_xhat_finite; fi

# a design that cannot work is a bad scene: exit 2, message names the key, no CSV written
expect_exit lqr_bad_weights 2 "$LEV" run scenes/lqr_setpoints.yaml --set 'input.q=[0, 0, 0, 0, 0]' --csv "$TMP/bad.csv"
expect_grep lqr_bad_weights_message 'input.q' "$TMP/err"
if [ ! -e "$TMP/bad.csv" ]; then pass lqr_bad_no_csv; else fail lqr_bad_no_csv; fi

# same seed, same bytes
"$LEV" run scenes/pid_disturbance.yaml --csv "$TMP/d1.csv" --quiet 2>/dev/null
"$LEV" run scenes/pid_disturbance.yaml --csv "$TMP/d2.csv" --quiet 2>/dev/null
if cmp -s "$TMP/d1.csv" "$TMP/d2.csv"; then pass disturbance_deterministic; else fail disturbance_deterministic; fi

# memory stays flat however long the run: a 1-hour closed-loop run
# (dt 10 ms, 360000 samples) peaks within 1 MB of a 1-minute run; a per-sample
# history of t, y and saturation would add about 6 MB. Not under the sanitizers,
# whose own bookkeeping (ASan's quarantine) grows with the number of frees.
if [ -n "${ASAN_OPTIONS:-}" ]; then
    echo "skip: flat_memory_1h under ASan"
elif [ -x /usr/bin/time ]; then
    short=$(/usr/bin/time -f %M "$LEV" run scenes/lqr_setpoints.yaml --set duration=60 --set dt=0.01 --quiet 2>&1 >/dev/null | tail -n 1)
    long=$(/usr/bin/time -f %M "$LEV" run scenes/lqr_setpoints.yaml --set duration=3600 --set dt=0.01 --quiet 2>&1 >/dev/null | tail -n 1)
    if [ "$((long - short))" -lt 1024 ]; then pass flat_memory_1h;
    else fail flat_memory_1h "peak RSS ${short} KB for 60 s, ${long} KB for 3600 s"; fi
    "$LEV" run scenes/lqr_setpoints.yaml --set duration=3600 --set dt=0.01 2>"$TMP/err1h" >/dev/null
    expect_grep summary_1h 'control: step 2 at 16.000 s: 0.5000 -> 0.3000 m: rise' "$TMP/err1h"
fi

# a setpoint the sphere cannot reach is a bad scene: exit 2, message, no CSV
expect_exit setpoint_out_of_travel 2 "$LEV" run scenes/pid_setpoints.yaml --set 'input.setpoints=[[0, 0.2], [5, 1.2]]' --csv "$TMP/bad_sp.csv"
expect_grep setpoint_out_of_travel_message "input.setpoints: height 1.2 m is outside the tube's travel \[0, 0.95\] m" "$TMP/err"
if [ ! -e "$TMP/bad_sp.csv" ]; then pass setpoint_out_of_travel_no_csv; else fail setpoint_out_of_travel_no_csv; fi
