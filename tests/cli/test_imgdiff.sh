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

# masks: a PNG of the golden's size; white pixels are not compared
PY=/usr/bin/python3
mkmask() {  # mkmask OUT W H VALUE  (a grey PNG written with zlib only)
    $PY - "$@" <<'PYEOF'
import struct, sys, zlib
out, w, h, v = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
raw = b"".join(b"\0" + bytes([v, v, v]) * w for _ in range(h))
open(out, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                      + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
PYEOF
}
size=$($PY -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); print(*struct.unpack(">II", d[16:24]))' $G/mid_tube.png)
set -- $size; W=$1; H=$2
mkmask "$TMP/white.png" "$W" "$H" 255
mkmask "$TMP/black.png" "$W" "$H" 0
mkmask "$TMP/small.png" 8 8 255
expect_exit imgdiff_mask_all 0 "$LEV" imgdiff $G/mid_tube.png $G/wide.png --mask "$TMP/white.png"
expect_grep imgdiff_mask_all_none_compared '(0 of 0 compared)' "$TMP/out"
expect_exit imgdiff_mask_none 1 "$LEV" imgdiff $G/mid_tube.png $G/wide.png --mask "$TMP/black.png"
expect_exit imgdiff_mask_size 2 "$LEV" imgdiff $G/mid_tube.png $G/wide.png --mask "$TMP/small.png"

# --max-diff: on_grille vs mid_tube differ in a small share of pixels (the sphere)
"$LEV" imgdiff $G/on_grille.png $G/mid_tube.png --min-psnr 0 >"$TMP/share" 2>/dev/null
share=$(sed -n 's/^differing pixels: \([0-9.]*\) %.*/\1/p' "$TMP/share")
below=$(awk -v s="$share" 'BEGIN { printf "%.4f", s / 2 }')
above=$(awk -v s="$share" 'BEGIN { printf "%.4f", s * 2 + 0.001 }')
expect_exit imgdiff_max_diff_pass 0 "$LEV" imgdiff $G/on_grille.png $G/mid_tube.png --min-psnr 0 --max-diff "$above"
expect_exit imgdiff_max_diff_fail 1 "$LEV" imgdiff $G/on_grille.png $G/mid_tube.png --min-psnr 0 --max-diff "$below"
expect_exit imgdiff_max_diff_bad 2 "$LEV" imgdiff $G/on_grille.png $G/mid_tube.png --max-diff 101

# folders paired by name; --update accepts the new renders
mkdir -p "$TMP/gold" "$TMP/new" "$TMP/dd"
cp $G/mid_tube.png $G/wide.png "$TMP/gold/"
cp $G/mid_tube.png "$TMP/new/mid_tube.png"; cp $G/on_grille.png "$TMP/new/wide.png"; cp $G/pinned_cap.png "$TMP/new/extra.png"
expect_exit imgdiff_dirs_fail 1 "$LEV" imgdiff "$TMP/gold" "$TMP/new" --diff "$TMP/dd"
expect_grep imgdiff_dirs_pairs 'folders: 2 pairs, 2 failed' "$TMP/out"
expect_grep imgdiff_dirs_no_golden 'extra.png: no golden' "$TMP/out"
[ -s "$TMP/dd/wide.png" ] && pass imgdiff_dirs_diff_written || fail imgdiff_dirs_diff_written
expect_exit imgdiff_dirs_update 0 "$LEV" imgdiff "$TMP/gold" "$TMP/new" --update
expect_exit imgdiff_dirs_after_update 0 "$LEV" imgdiff "$TMP/gold" "$TMP/new"
expect_grep imgdiff_dirs_after_update_pairs 'folders: 3 pairs, 0 failed' "$TMP/out"
rm "$TMP/new/mid_tube.png"
expect_exit imgdiff_dirs_missing 1 "$LEV" imgdiff "$TMP/gold" "$TMP/new"
expect_grep imgdiff_dirs_missing_msg 'mid_tube.png: missing in' "$TMP/out"
expect_exit imgdiff_file_vs_dir 2 "$LEV" imgdiff $G/mid_tube.png "$TMP/new"
expect_exit imgdiff_update_new_file 0 "$LEV" imgdiff "$TMP/newgold.png" $G/wide.png --update
expect_exit imgdiff_update_then_same 0 "$LEV" imgdiff "$TMP/newgold.png" $G/wide.png
