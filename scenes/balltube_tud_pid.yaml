# PID height control on the TU Dresden ball in tube (preset balltube_tud:
# gap-flow law, PT2 motor, 64.4 mm x 1.5 m tube, 60 mm 2.8 g ball, 12 V).
# The ball climbs 0.3 -> 0.8 m and comes down to 0.5 m. Hover voltage as
# feed-forward (v* = omega*/k_s = 7.50 V), derivative on the measurement.
# About 22 % overshoot and 2 % settling in about 8 s for either step.
# Gains from the linearization (levitator analyze): G(s) = 42.67 /
# (s (s + 11.74) (s^2 + 5.92 s + 16.32)), a crossover near 1.3 rad/s.
preset: balltube_tud
duration: 30.0
dt: 0.001
seed: 1
initial:
  y: 0.3
  omega: hover        # and omega' = 0
input:
  type: pid
  kp: 8.0             # V/m
  ki: 3.0             # V/(m s)
  kd: 4.0             # V s/m
  d_filter: 0.02      # s
  sample_period: 0.01 # s
  anti_windup: clamp
  setpoints: [[0, 0.3], [10, 0.8], [20, 0.5]]
sensor:
  period: 0.01        # s
  noise_std: 0.001    # m
  quantization: 0.001 # m
  range_min: 0.0
  range_max: 1.5
output:
  csv_period: 0.01
