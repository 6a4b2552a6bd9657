# A pulse on FloatShield (preset floatshield): 40 % (below the 45 % hover:
# the ball rests on the grille, the fan has run at 40 % for a while, a =
# 0.21338 x 40 = 8.535 m/s), 48 % for 1 s (the air speed rises with the
# lag's time constant 0.49 s towards 10.24 m/s: the ball lifts once a passes
# a* = 9.602 m/s and climbs), then 40 % again: it falls back to the grille.
preset: floatshield
duration: 6.0
dt: 0.001
input:
  type: pulse
  base: 40.0       # %, below hover
  level: 48.0      # %, above hover
  start: 0.5       # s
  width: 1.0       # s
initial:
  airspeed: 8.535  # m/s, the fan at 40 %
