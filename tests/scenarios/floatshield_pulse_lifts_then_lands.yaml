# A pulse on FloatShield: 40 % (a = 8.535 m/s, below a* = 9.601 m/s: on the
# grille), 48 % from 0.5 s to 1.5 s (a rises with tau = 0.49 s towards
# 10.24 m/s: past a* at about 1 s, the ball lifts), then 40 % again: the air
# speed falls below a* and the ball comes back to the grille.
preset: floatshield
duration: 6.0
dt: 0.001
initial:
  airspeed: 8.535
input:
  type: pulse
  base: 40.0
  level: 48.0
  start: 0.5
  width: 1.0
expect:
  - y.max over [0, 0.9] < 0.000001
  - y.max > 0.05
  - contact.cap.count == 0
  - contact.grille.time over [4, 6] > 1.99
  - y.final < 0.000001
