# The picture of the sphere pinned under the cap at 9 V (cap_pins_at_9v.yaml,
# the scene of the golden image tests/golden/scene_top_cap.png at 3 s): the
# frame rendered now matches it (40 dB: the threshold of the golden-image
# tests, tests/cli/test_render.sh).
preset: paper
duration: 3.0
dt: 0.001
input:
  type: constant
  volts: 9.0
render:
  width: 320
  height: 240
expect:
  - snapshot 3.0 matches ../golden/scene_top_cap.png psnr >= 40
  - contact.cap.count >= 1
