# levitator imgdiff: identical, slightly different, very different images; exit codes.
. tests/cli/lib.sh
G=tests/golden
expect_exit imgdiff_identical 0 "$LEV" imgdiff $G/mid_tube.png $G/mid_tube.png
expect_grep imgdiff_identical_inf 'psnr: inf dB' "$TMP/out"
expect_grep imgdiff_identical_zero 'differing pixels: 0.0000 %' "$TMP/out"
# very different: another golden frame, with a difference image
expect_exit imgdiff_different 1 "$LEV" imgdiff $G/mid_tube.png $G/wide.png --diff "$TMP/d.png"
[ -s "$TMP/d.png" ] && pass imgdiff_diff_written || fail imgdiff_diff_written "no $TMP/d.png"
# slightly different: on_grille vs mid_tube differ only near the sphere, passes a low threshold
expect_exit imgdiff_low_threshold 0 "$LEV" imgdiff $G/on_grille.png $G/mid_tube.png --min-psnr 5
expect_exit imgdiff_high_threshold 1 "$LEV" imgdiff $G/on_grille.png $G/mid_tube.png --min-psnr 60
expect_exit imgdiff_missing 2 "$LEV" imgdiff $G/mid_tube.png "$TMP/none.png"
expect_exit imgdiff_usage 2 "$LEV" imgdiff $G/mid_tube.png
expect_exit imgdiff_bad_psnr 2 "$LEV" imgdiff $G/mid_tube.png $G/mid_tube.png --min-psnr abc
