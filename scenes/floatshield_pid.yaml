# PID height control on FloatShield (preset floatshield: the air-speed law,
# the lag actuator, input in percent, its time-of-flight sensor at 25 ms with
# 1.5 mm noise). The ball climbs 50 -> 150 mm and comes down to 80 mm. Hover
# input as feed-forward (u* = 45 %), derivative on the measurement.
# Gains from the linearization (levitator analyze scenes/floatshield_hover.yaml):
#   G(s) = 0.8909 / (s (s + 2.043)^2)  (m per %),
# a type-1 plant (the published law: the height integrates the input) with
# the lag's pole and the ball's drag pole both at 2 g / a* = 2.04 1/s. The
# integral (zero at ki/kp = 0.27 1/s) removes the offset a drifting hover
# input leaves (38.5 .. 52 % on real rigs); kept that low, it costs a slow
# tail rather than overshoot. About 18 % overshoot for either step, 2 %
# settling in about 11 s (tests/scenarios/floatshield_pid_settles.yaml).
preset: floatshield
duration: 32.0
dt: 0.001
seed: 1
initial:
  y: 0.05
  airspeed: hover     # a* = 9.602 m/s
input:
  type: pid
  kp: 30.0            # %/m
  ki: 8.0             # %/(m s)
  kd: 20.0            # % s/m
  d_filter: 0.03      # s
  sample_period: 0.025 # s, the shield's loop
  anti_windup: clamp
  setpoints: [[0, 0.05], [2, 0.15], [17, 0.08]]
output:
  csv_period: 0.025
