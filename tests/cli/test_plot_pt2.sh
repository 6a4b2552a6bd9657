#!/bin/sh
# levitator plot --scene with a PT2 motor (motor.model pt2, preset
# balltube_tud): the model has no armature current, so the CSV's i_a column
# is there and holds 0 (the column contract is the same for every motor
# model), and with --scene naming the scene the i_a panel's title says there
# is no current; v and omega keep the DC motor's labels (volts, fan speed in
# rad/s): those panels are pixel-identical to the plain figure.  The PDF's
# text (pdftotext) shows the titles.
. "$(dirname "$0")/lib.sh"
T="timeout 120"
S=scenes/balltube_tud_pulse.yaml
$T "$LEV" run "$S" --quiet --set duration=2 --set output.csv_period=0.01 --csv "$TMP/pt2.csv" 2>"$TMP/err" \
    && pass plot_pt2_csv || fail plot_pt2_csv "$(head -c 300 "$TMP/err")"
# the CSV keeps t,v,i_a,omega,y,vy first; i_a is 0 on every row, omega the fan (8 V: > 400 rad/s at 2 s)
if head -n 1 "$TMP/pt2.csv" | grep -q '^t,v,i_a,omega,y,vy,'; then pass plot_pt2_csv_header
else fail plot_pt2_csv_header "$(head -n 1 "$TMP/pt2.csv")"; fi
awk -F, 'NR > 1 { n++; if ($3 + 0 != 0 || $3 == "nan") bad++ } END { exit !(n == 201 && bad == 0) }' \
    "$TMP/pt2.csv" && pass plot_pt2_csv_current_zero || fail plot_pt2_csv_current_zero "$(sed -n 2,4p "$TMP/pt2.csv")"
awk -F, 'END { exit !($4 > 400) }' "$TMP/pt2.csv" && pass plot_pt2_csv_fan_speed \
    || fail plot_pt2_csv_fan_speed "$(tail -n 1 "$TMP/pt2.csv")"
# the titles, from the PDF's text
expect_exit plot_pt2_pdf 0 $T "$LEV" plot "$TMP/pt2.csv" --scene "$S" --out "$TMP/pt2.pdf"
$T pdftotext "$TMP/pt2.pdf" "$TMP/pt2.txt" 2>/dev/null
expect_grep plot_pt2_no_current_title "Armature current (none: motor.model pt2)" "$TMP/pt2.txt"
expect_grep plot_pt2_voltage_title "Applied voltage" "$TMP/pt2.txt"
expect_grep plot_pt2_fan_title "Fan speed" "$TMP/pt2.txt"
expect_exit plot_pt2_plain_pdf 0 $T "$LEV" plot "$TMP/pt2.csv" --out "$TMP/plain.pdf"
$T pdftotext "$TMP/plain.pdf" "$TMP/plain.txt" 2>/dev/null
if grep -q "none: motor.model" "$TMP/plain.txt"; then fail plot_pt2_plain_title_plain
else pass plot_pt2_plain_title_plain; fi
# pixels: the i_a panel differs from the plain figure, v and omega do not
expect_exit plot_pt2_scene_png 0 $T "$LEV" plot "$TMP/pt2.csv" --columns i_a --scene "$S" --out "$TMP/i.png"
expect_exit plot_pt2_plain_png 0 $T "$LEV" plot "$TMP/pt2.csv" --columns i_a --out "$TMP/i_plain.png"
expect_exit plot_pt2_current_differs 1 "$LEV" imgdiff "$TMP/i_plain.png" "$TMP/i.png" --max-diff 0 --min-psnr 0
expect_exit plot_pt2_vw_scene 0 $T "$LEV" plot "$TMP/pt2.csv" --columns v,omega --scene "$S" --out "$TMP/vw.png"
expect_exit plot_pt2_vw_plain 0 $T "$LEV" plot "$TMP/pt2.csv" --columns v,omega --out "$TMP/vw_plain.png"
expect_exit plot_pt2_vw_identical 0 "$LEV" imgdiff "$TMP/vw_plain.png" "$TMP/vw.png" --max-diff 0
