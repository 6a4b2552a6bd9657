# The height-decay term gives FloatShield a hover height per input: with
# fan.height_decay k_h = 20 1/s and u = 50 %, B (a - k_h y)^2 = m g at
#   y* = (k u - sqrt(m g / B)) / k_h = (10.66817 - 9.60135) / 20 = 53.341 mm
# (k = 9.60135 / 45 m/s per %). From 20 mm the ball overshoots and settles
# there (decay rate B z / m = 1.0 1/s).
preset: floatshield
duration: 20.0
dt: 0.001
fan:
  height_decay: 20.0
initial:
  y: 0.02
  airspeed: 10.668169967530691   # m/s, the fan at rest at 50 %
input:
  type: constant
  volts: 50.0
expect:
  - y.max > 0.06
  - y.mean over [15, 20] > 0.053331
  - y.mean over [15, 20] < 0.053351
  - y.final > 0.053339
  - y.final < 0.053343
  - contact.cap.count == 0
