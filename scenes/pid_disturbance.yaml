# Lateral turbulence pushes the sphere into the tube wall (random force of
# 2 mN per horizontal axis, about 10 % of its weight, redrawn every 50 ms)
# while the PID of pid_setpoints.yaml holds it at 0.4 m. Wall friction and
# the rubbing show up in the CSV's wall column and the height error.
preset: paper
duration: 20.0
dt: 0.001
seed: 3
initial:
  y: 0.4
  omega: hover
  i_a: hover
input:
  type: pid
  kp: 3.14
  ki: 1.68
  kd: 1.86
  d_filter: 0.005
  sample_period: 0.01
  anti_windup: clamp
  setpoints: [[0, 0.4], [10, 0.5]]
sensor:
  period: 0.01
  noise_std: 0.001
  quantization: 0.001
  range_min: 0.0
  range_max: 1.0
disturbance:
  force_std: 0.002    # N
  interval: 0.05      # s
output:
  csv_period: 0.01
