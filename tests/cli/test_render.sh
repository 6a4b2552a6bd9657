# CLI tests of rendering: scene golden images, --frames, --video
# paths, bad render settings (exit 2, nothing written).  The MP4 itself is
# decoded in tests/render/test_video.c (test_cli_video).
. tests/cli/lib.sh

# ---- golden images of scenes (regenerate with `make golden`) ----------------
# the same images from both GL backends (gl_context.h: OSMesa, EGL surfaceless)
for gl in osmesa egl; do
    mkdir -p "$TMP/golden-$gl"
    if sh tests/golden/scenes.sh "$LEV" "$TMP/golden-$gl" --gl $gl 2>"$TMP/err"; then pass "render golden scenes ($gl)"; else fail "render golden scenes ($gl)" "$(head -c 600 "$TMP/err")"; fi
    for ref in tests/golden/scene_*.png; do
        g=$(basename "$ref" .png)
        expect_exit "golden $g, $gl (PSNR >= 40 dB)" 0 "$LEV" imgdiff "$TMP/golden-$gl/$g.png" "$ref" --min-psnr 40
    done
done
# and the check can fail: two different scenes are far apart
expect_exit "golden images differ between scenes" 1 "$LEV" imgdiff \
    tests/golden/scene_default_rising.png tests/golden/scene_top_cap.png --min-psnr 40

# ---- --frames: one PNG per 1 / fps from t = 0 to duration inclusive ---------
expect_exit "frames run" 0 "$LEV" run scenes/default.yaml --quiet --set duration=0.5 \
    --set render.width=160 --set render.height=120 --set render.fps=20 --frames "$TMP/fr"
n=$(ls "$TMP/fr" | grep -c '^frame_[0-9]\{6\}\.png$')
if [ "$n" -eq 11 ]; then pass "frames count = duration * fps + 1"; else fail "frames count = duration * fps + 1" "got $n, want 11"; fi
if [ -f "$TMP/fr/frame_000010.png" ] && [ ! -f "$TMP/fr/frame_000011.png" ]; then pass "frames numbered from 0"; else fail "frames numbered from 0" "$(ls "$TMP/fr" | tail -n 3)"; fi

# ---- --video: the file appears (decoded in test_video) -----------------------
expect_exit "video run" 0 "$LEV" run scenes/default.yaml --quiet --set duration=0.5 \
    --set render.width=160 --set render.height=120 --video "$TMP/v.mp4"
if [ -s "$TMP/v.mp4" ] && [ "$(ls "$TMP" | grep -c 'v.mp4.tmp')" -eq 0 ]; then pass "video written, no temp file"; else fail "video written, no temp file" "$(ls -la "$TMP")"; fi

# ---- bad render settings: exit 2, a message naming the key, nothing written --
bad() {   # bad NAME PATTERN ARGS...
    what=$1; pat=$2; shift 2
    rm -rf "$TMP/o"; mkdir -p "$TMP/o"
    expect_exit "bad: $what exits 2" 2 "$LEV" run scenes/default.yaml --quiet --set duration=0.2 "$@"
    expect_grep "bad: $what names it" "$pat" "$TMP/err"
    if [ -z "$(ls -A "$TMP/o")" ]; then pass "bad: $what writes nothing"; else fail "bad: $what writes nothing" "$(ls -A "$TMP/o")"; fi
}
bad "odd width with --video" "even render.width" --set render.width=321 --video "$TMP/o/v.mp4"
bad "render.msaa=3" "render.msaa" --set render.msaa=3 --snapshot 0.1="$TMP/o/s.png"
bad "unknown camera" "render.camera" --set render.camera=fisheye --video "$TMP/o/v.mp4"
bad "unwritable --video path" "not writable" --video /proc/levitator/v.mp4 --snapshot 0.1="$TMP/o/s.png"
bad "zero fps with --frames" "render.fps" --set render.fps=0 --frames "$TMP/o/f"
bad "snapshot after the end" "outside" --snapshot 5="$TMP/o/s.png"
bad "unknown --gl" "--gl" --gl vulkan --snapshot 0.1="$TMP/o/s.png"
bad "render.crf=52" "render.crf" --set render.crf=52 --video "$TMP/o/v.mp4"
bad "chart range min >= max" "render.chart.left_range" --set "render.chart.left_range=[0.5, 0.2]" --snapshot 0.1="$TMP/o/s.png"
bad "chart range of 3 numbers" "render.chart.right_range" --set "render.chart.right_range=[0, 1, 2]" --snapshot 0.1="$TMP/o/s.png"
bad "unknown chart channel" "render.chart.left" --set render.chart.left=speed --snapshot 0.1="$TMP/o/s.png"
