# PID height control: the sphere climbs 0.2 -> 0.5 m and comes down to 0.3 m.
# PID on the measured height, derivative on the measurement (no kick at the
# steps), hover voltage as feed-forward, conditional-integration anti-windup.
# Gains tuned on the linearized loop: crossover near 2.5 rad/s; expect about
# 20 % overshoot and 2 % settling in about 5 s for the 0.3 m step (a triple
# integrator at high frequency: height, speed and the 183 ms motor lag).
preset: paper
duration: 24.0
dt: 0.001
seed: 1
initial:
  y: 0.2
  omega: hover
  i_a: hover
input:
  type: pid
  kp: 3.14            # V/m
  ki: 1.68            # V/(m s)
  kd: 1.86            # V s/m
  d_filter: 0.005     # s
  sample_period: 0.01 # s
  anti_windup: clamp
  setpoints: [[0, 0.2], [8, 0.5], [16, 0.3]]
sensor:               # time-of-flight-like height sensor
  period: 0.01        # s
  noise_std: 0.001    # m
  quantization: 0.001 # m
  delay: 0.0          # s
  range_min: 0.0
  range_max: 1.0
output:
  csv_period: 0.01
