#!/bin/sh
# The paper figures fit for print: `make figures` written
# into a scratch folder; every figure has nothing but background in its
# outermost 4 px (no legend or label cut at the edge); in the stacked time
# plots each panel's title sits nearer its own frame than the tick labels of
# the panel above (tests/cli/figcheck.py finds frames and text rows in the
# pixels); PDF and SVG output rasterised (pdftoppm, rsvg-convert) at the
# PNG's size have the PNG's edges (overlap >= 0.8).
. "$(dirname "$0")/lib.sh"
T="timeout 300"
CHK="python3 tests/cli/figcheck.py"
BUILD=$(dirname "$LEV")

# the binary under test as it is (FIG_LEV: not rebuilt, e.g. without make
# asan's sanitizer flags); BUILD only names a scratch folder here
if $T env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s --no-print-directory figures FIG_LEV="$LEV" \
    BUILD="$TMP/build" FIG_TMP="$TMP/csv" FIG="$TMP/fig" >"$TMP/make.out" 2>&1; then
    pass make_figures
else
    fail make_figures "$(tail -n 5 "$TMP/make.out")"
fi
n=0; bad=""
for f in "$TMP"/fig/*.png; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    $CHK margin "$f" 4 >"$TMP/m.out" || bad="$bad $(cat "$TMP/m.out")"
done
if [ -z "$bad" ] && [ "$n" -ge 8 ]; then pass "figures_margin_band ($n figures)"; else fail figures_margin_band "$n figures" "$bad"; fi
for f in fig09_pulse fig10_pulse_train fig_mismatch_pulse; do
    if $CHK titles "$TMP/fig/$f.png" >"$TMP/t.out" 2>&1; then
        pass "figure_titles_by_their_panels $f"
    else
        fail "figure_titles_by_their_panels $f" "$(cat "$TMP/t.out")"
    fi
done

# PDF and SVG: the same plot as the PNG, rasterised at its size (1000 x 560 pt = px at 72 dpi)
$T "$LEV" run scenes/paper_pulse.yaml --quiet --set output.csv_period=0.01 --csv "$TMP/p.csv" >/dev/null 2>&1
for ext in png pdf svg; do
    $T "$LEV" plot "$TMP/p.csv" --columns y --out "$TMP/p.$ext" >/dev/null 2>"$TMP/plot.err" ||
        fail "plot_$ext" "$(cat "$TMP/plot.err")"
done
$T pdftoppm -png -r 72 -singlefile "$TMP/p.pdf" "$TMP/p_pdf" 2>/dev/null
$T rsvg-convert -b white -w 1000 -h 560 -o "$TMP/p_svg.png" "$TMP/p.svg" 2>/dev/null
for v in pdf svg; do
    if [ -f "$TMP/p_$v.png" ] && $CHK similar "$TMP/p.png" "$TMP/p_$v.png" 0.8 >"$TMP/s.out" 2>&1; then
        pass "figure_${v}_matches_png ($(sed 's/.*edge overlap \([0-9.]*\).*/\1/' "$TMP/s.out"))"
    else
        fail "figure_${v}_matches_png" "$(cat "$TMP/s.out" 2>/dev/null)"
    fi
done
