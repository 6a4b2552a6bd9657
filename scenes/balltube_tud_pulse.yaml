# A pulse on the TU Dresden ball in tube (preset balltube_tud): 7 V (below
# the hover voltage 7.5015 V: the ball rests on the grille), 8 V for 3 s
# (the ball climbs near its terminal speed k_V (omega - omega*) / A_ball,
# about 0.11 m/s: the gap law damps it), then 7 V again: it sinks back.
preset: balltube_tud
duration: 10.0
dt: 0.001
input:
  type: pulse
  base: 7.0      # V, below hover
  level: 8.0     # V, above hover
  start: 1.0     # s
  width: 3.0     # s
