#!/bin/sh
# levitator plot and the figure files: every CSV the shipped scenes write can be
# plotted (closed-loop CSVs hold `nan` in xhat_* without an observer), the
# format follows the extension (magic bytes), --columns / --labels / --title.
. "$(dirname "$0")/lib.sh"
T="timeout 120"

# 1. every shipped scene, 0.3 s, CSV, then plot it; the summary never prints "-0"
bad_plot=""; bad_zero=""; n=0
for s in scenes/*.yaml; do
    b=$(basename "$s" .yaml)
    if ! $T "$LEV" run "$s" --set duration=0.3 --csv "$TMP/$b.csv" >/dev/null 2>"$TMP/$b.err"; then
        bad_plot="$bad_plot $b(run)"; continue
    fi
    n=$((n + 1))
    if grep -E -e '(^|[^0-9.e])-0(\.0*)?([^0-9.]|$)' "$TMP/$b.err" >/dev/null; then
        bad_zero="$bad_zero $b: $(grep -E -e '(^|[^0-9.e])-0(\.0*)?([^0-9.]|$)' "$TMP/$b.err" | head -n 1)"
    fi
    if ! $T "$LEV" plot "$TMP/$b.csv" --out "$TMP/$b.png" 2>"$TMP/plot.err" || [ ! -s "$TMP/$b.png" ]; then
        bad_plot="$bad_plot $b: $(head -c 200 "$TMP/plot.err")"
    fi
done
if [ -z "$bad_plot" ] && [ "$n" -ge 10 ]; then pass "plot_every_scene_csv ($n scenes)"; else fail plot_every_scene_csv "$bad_plot"; fi
if [ -z "$bad_zero" ]; then pass summary_no_negative_zero; else fail summary_no_negative_zero "$bad_zero"; fi
# the closed-loop CSV does hold nan (else the test above proves nothing about it)
if grep -q ',nan' "$TMP/pid_setpoints.csv"; then pass closed_loop_csv_has_nan; else fail closed_loop_csv_has_nan; fi

# 2. format by extension: magic bytes of PNG, PDF, SVG; anything else exit 2, no file
C="$TMP/pid_setpoints.csv"
expect_exit plot_pdf 0 "$LEV" plot "$C" --out "$TMP/f.pdf"
if [ "$(head -c 5 "$TMP/f.pdf")" = "%PDF-" ]; then pass plot_pdf_magic; else fail plot_pdf_magic "$(head -c 16 "$TMP/f.pdf" | od -c | head -n 2)"; fi
expect_exit plot_svg 0 "$LEV" plot "$C" --out "$TMP/f.SVG"
if head -c 400 "$TMP/f.SVG" | grep -q '<svg'; then pass plot_svg_magic; else fail plot_svg_magic; fi
expect_exit plot_png 0 "$LEV" plot "$C" --out "$TMP/f.png"
if [ "$(head -c 4 "$TMP/f.png" | od -An -tx1 | tr -d ' \n')" = "89504e47" ]; then pass plot_png_magic; else fail plot_png_magic; fi
expect_exit plot_jpg_refused 2 "$LEV" plot "$C" --out "$TMP/f.jpg"
expect_grep plot_jpg_message "unsupported figure format" "$TMP/err"
if [ ! -e "$TMP/f.jpg" ]; then pass plot_jpg_no_file; else fail plot_jpg_no_file; fi
expect_exit analyze_bode_pdf 0 "$LEV" analyze scenes/paper_pulse.yaml --bode "$TMP/b.pdf" --rlocus "$TMP/r.svg" --title "My title"
if [ "$(head -c 5 "$TMP/b.pdf")" = "%PDF-" ] && head -c 400 "$TMP/r.svg" | grep -q '<svg'; then pass analyze_pdf_svg_magic; else fail analyze_pdf_svg_magic; fi
expect_exit analyze_bad_ext 2 "$LEV" analyze scenes/paper_pulse.yaml --bode "$TMP/b.gif"
expect_exit identify_pdf 0 "$LEV" identify --plot "$TMP/i.pdf" --spinup "$TMP/s.svg" --title "T"
if [ "$(head -c 5 "$TMP/i.pdf")" = "%PDF-" ]; then pass identify_pdf_magic; else fail identify_pdf_magic; fi
expect_exit identify_bad_ext 2 "$LEV" identify --spinup "$TMP/s.eps"
expect_exit plot_title 0 "$LEV" plot "$C" --out "$TMP/t1.png" --title "A title"

# 3. --columns, --labels
expect_exit plot_columns 0 "$LEV" plot "$C" "$TMP/lqr_setpoints.csv" --columns y,u,xhat_y --labels pid,lqr --out "$TMP/c.png"
expect_exit plot_columns_unknown 2 "$LEV" plot "$C" --columns y,nosuch --out "$TMP/c2.png"
expect_grep plot_columns_unknown_msg "nosuch: no such column" "$TMP/err"
expect_exit plot_labels_too_few 2 "$LEV" plot "$C" "$TMP/hover.csv" --labels one --out "$TMP/l.png"
expect_exit plot_labels_too_many 2 "$LEV" plot "$C" --labels one,two --out "$TMP/l.png"
expect_exit plot_labels_empty 2 "$LEV" plot "$C" "$TMP/hover.csv" --labels one, --out "$TMP/l.png"
if [ ! -e "$TMP/l.png" ]; then pass plot_labels_no_file; else fail plot_labels_no_file; fi
# a setpoint column adds an entry to the key: the image differs from the same plot without it
cut -d, -f1-12 "$C" > "$TMP/nosp.csv"
"$LEV" plot "$C" --columns y --out "$TMP/sp1.png" 2>/dev/null
"$LEV" plot "$TMP/nosp.csv" --columns y --out "$TMP/sp0.png" 2>/dev/null
if [ -s "$TMP/sp1.png" ] && [ -s "$TMP/sp0.png" ] && ! cmp -s "$TMP/sp1.png" "$TMP/sp0.png"; then pass plot_setpoint_drawn; else fail plot_setpoint_drawn; fi
# a genuinely broken number is still refused
printf 't,v,i_a,omega,y,vy\n0,1,2,3,4,inf\n' > "$TMP/inf.csv"
expect_exit plot_inf_refused 2 "$LEV" plot "$TMP/inf.csv" --out "$TMP/inf.png"

# 4. the linear plants flag the grille from t = 0 like the 3-D model; the paper's
# model lifts the sphere at 3.5 V only in deviations from hover (v* = 3.2075 V)
for m in nonlinear linear paper-linear paper-deviation; do
    "$LEV" run scenes/paper_pulse.yaml --model $m --quiet --set duration=4 --set output.csv_period=0.01 --csv "$TMP/m-$m.csv" 2>/dev/null
done
g=$(for m in nonlinear linear paper-linear paper-deviation; do sed -n 2p "$TMP/m-$m.csv" | cut -d, -f10; done | tr -d '\n')
if [ "$g" = "1111" ]; then pass linear_grille_flag_t0; else fail linear_grille_flag_t0 "grille at t=0 per model: $g"; fi
ymax() { awk -F, 'NR > 1 && $5 > m { m = $5 } END { printf "%.4f", m + 0 }' "$1"; }
if awk -v a="$(ymax "$TMP/m-paper-deviation.csv")" -v b="$(ymax "$TMP/m-paper-linear.csv")" 'BEGIN { exit !(a > 0.05 && b == 0) }'; then
    pass paper_deviation_lifts
else
    fail paper_deviation_lifts "ymax deviation $(ymax "$TMP/m-paper-deviation.csv"), as printed $(ymax "$TMP/m-paper-linear.csv")"
fi
expect_exit model_unknown 2 "$LEV" run scenes/paper_pulse.yaml --model paper --quiet

# 5. --video by extension: MP4 (ftyp box), MKV (EBML magic 1a 45 df a3), else exit 2 and no file
expect_exit video_mkv 0 timeout 120 "$LEV" run scenes/hover.yaml --set duration=0.2 --quiet --video "$TMP/v.mkv"
if [ "$(head -c 4 "$TMP/v.mkv" | od -An -tx1 | tr -d ' \n')" = "1a45dfa3" ]; then pass video_mkv_magic; else fail video_mkv_magic; fi
expect_exit video_mp4 0 timeout 120 "$LEV" run scenes/hover.yaml --set duration=0.2 --quiet --video "$TMP/v.MP4"
if [ "$(head -c 8 "$TMP/v.MP4" | tail -c 4)" = "ftyp" ]; then pass video_mp4_magic; else fail video_mp4_magic; fi
expect_exit video_avi_refused 2 "$LEV" run scenes/hover.yaml --set duration=0.2 --quiet --video "$TMP/v.avi"
expect_grep video_avi_message "unsupported video format" "$TMP/err"
if [ ! -e "$TMP/v.avi" ]; then pass video_avi_no_file; else fail video_avi_no_file; fi

# 6. output.extra_columns: the physics of the added columns.  At rest on the grille
# with the fan off the grille carries the weight m g = 0.002 kg x 9.81 m/s^2.
expect_exit extra_columns 0 "$LEV" run scenes/hover.yaml --quiet --set duration=1.5 --set input.volts=0 \
    --set initial.y=0 --set initial.omega=0 --set initial.i_a=0 --set output.extra_columns=true --csv "$TMP/x.csv"
head -n 1 "$TMP/x.csv" | grep -q ',cap,vx,vz,radial,spin_x,spin_y,spin_z,f_grille,f_wall,f_cap$' && pass extra_columns_header || fail extra_columns_header "$(head -n 1 "$TMP/x.csv")"
f=$(tail -n 1 "$TMP/x.csv" | cut -d, -f19)
awk -v f="$f" 'BEGIN { exit !(f > 0.0196 * 0.99 && f < 0.0196 * 1.01) }' && pass "grille force = m g ($f N)" || fail "grille force = m g" "got $f N, want 0.01962"
# default stays narrow
"$LEV" run scenes/hover.yaml --quiet --set duration=0.1 --csv "$TMP/n.csv"
[ "$(head -n 1 "$TMP/n.csv")" = "t,v,i_a,omega,y,vy,v_cmd,x,z,grille,wall,cap" ] && pass csv_default_columns || fail csv_default_columns
# wall contact: the wall pushes while the flag is set (a sphere pressed to it)
"$LEV" run scenes/wall_contact.yaml --quiet --set duration=3 --set output.extra_columns=true --csv "$TMP/w.csv"
awk -F, 'NR > 1 && $11 == 1 { n++; if ($20 > 0) p++ } NR > 1 && $11 == 0 && $20 != 0 { bad++ }
         END { exit !(n > 0 && p > 0.9 * n && bad == 0) }' "$TMP/w.csv" && pass wall_force_with_flag || fail wall_force_with_flag

# 7. events of wall_contact.yaml: sorted, merged (no two wall events closer than 10 ms)
"$LEV" run scenes/wall_contact.yaml --quiet --set duration=10 --events "$TMP/ev.csv"
awk -F, 'NR > 1 { if ($1 + 0 < prev) unsorted++; prev = $1 + 0
                  if ($3 == "wall") { if (we != "" && $1 - we < 0.010 - 1e-9) close_++; we = $2 + 0; n++ } }
         END { exit !(n > 0 && !unsorted && !close_) }' "$TMP/ev.csv" && pass events_sorted_merged || fail events_sorted_merged "$(head -5 "$TMP/ev.csv")"
head -n 1 "$TMP/ev.csv" | grep -q '^start,end,kind,impact_speed,peak_penetration,duration,peak_penetration_um,contacts$' && pass events_header || fail events_header
