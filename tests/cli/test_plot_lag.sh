#!/bin/sh
# levitator plot --scene: the CSV of a lag run (motor.model lag, FloatShield)
# holds the input u in v and the air speed in omega; with --scene naming the
# scene the figure's labels say so (u (%), a (m/s)), so it differs from the
# plain figure; a DC scene changes nothing; a bad scene is exit 2 with the
# loader's FILE:LINE message and no figure written.
. "$(dirname "$0")/lib.sh"
T="timeout 120"
S=scenes/floatshield_pulse.yaml
$T "$LEV" run "$S" --quiet --set duration=2 --set output.csv_period=0.01 --csv "$TMP/fs.csv" 2>"$TMP/err" \
    && pass plot_lag_csv || fail plot_lag_csv "$(head -c 300 "$TMP/err")"
expect_exit plot_lag_scene 0 $T "$LEV" plot "$TMP/fs.csv" --columns v,omega --scene "$S" --out "$TMP/lag.png"
expect_exit plot_lag_plain 0 $T "$LEV" plot "$TMP/fs.csv" --columns v,omega --out "$TMP/plain.png"
# the labels differ: some pixels change (imgdiff exit 1 at --max-diff 0)
expect_exit plot_lag_labels_differ 1 "$LEV" imgdiff "$TMP/plain.png" "$TMP/lag.png" --max-diff 0 --min-psnr 0
# a DC scene's labels are the plain ones: identical pixels
expect_exit plot_dc_scene_same 0 $T "$LEV" plot "$TMP/fs.csv" --columns v,omega --scene scenes/default.yaml \
    --out "$TMP/dc.png"
expect_exit plot_dc_scene_identical 0 "$LEV" imgdiff "$TMP/plain.png" "$TMP/dc.png" --max-diff 0
# a bad scene: exit 2, FILE:LINE: KEY message, nothing written
printf 'preset: floatshield\nmotor:\n  model: lagg\n' > "$TMP/bad.yaml"
expect_exit plot_bad_scene 2 $T "$LEV" plot "$TMP/fs.csv" --scene "$TMP/bad.yaml" --out "$TMP/bad.png"
expect_grep plot_bad_scene_message "bad.yaml:3: motor.model" "$TMP/err"
if [ ! -e "$TMP/bad.png" ]; then pass plot_bad_scene_no_file; else fail plot_bad_scene_no_file; fi
expect_exit plot_scene_needs_value 2 "$LEV" plot "$TMP/fs.csv" --out "$TMP/x.png" --scene
