# The demo: the sphere rests on the fan grille; a 3.8 V pulse spins the fan up,
# the air lifts the sphere about half way up the tube, the fan is switched off
# and the sphere falls back, bounces on the grille and comes to rest.
preset: paper
duration: 6.0
dt: 0.001
input:
  type: pulse
  base: 0.0      # V
  level: 3.8     # V
  start: 0.5     # s
  width: 1.2     # s
