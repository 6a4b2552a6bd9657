# The PID of scenes/pid_disturbance.yaml holding 0.4 m then 0.5 m against a
# lateral random force of 2 mN (10 % of the weight) that rubs the sphere on
# the wall: the wall is touched, yet the height error once settled stays
# within a few sensor quantization steps (1 mm each) and the 2 % band.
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
  force_std: 0.002
  interval: 0.05
expect:
  - contact.wall.count >= 1
  # holding 0.4 m: within 5 mm (5 quantization steps); the window ends before
  # the setpoint moves at 10 s (a window includes both ends)
  - error.max over [2, 9.99] < 0.005
  - control.1.settling_time < 10
  - control.1.error_max < 0.006
