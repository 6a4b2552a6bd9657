# The LQR with integral action of scenes/lqr_setpoints.yaml.  Its bounds: an
# overshoot under 10 % of the 0.3 m step (0.03 m: the sphere stays 0.4 m clear
# of the cap at 0.95 m), settling within 4 s, half the 8 s between setpoints,
# and once settled no error beyond the 2 % band (6 mm).
preset: paper
duration: 24.0
dt: 0.001
seed: 1
initial:
  y: 0.2
  omega: hover
  i_a: hover
input:
  type: state_feedback
  sample_period: 0.01
  q: [0, 0, 10000, 100, 20000]
  r: 1.0
  observer_speed: 3
  anti_windup: clamp
  setpoints: [[0, 0.2], [8, 0.5], [16, 0.3]]
sensor:
  period: 0.01
  noise_std: 0.001
  quantization: 0.001
  range_min: 0.0
  range_max: 1.0
expect:
  - control.1.overshoot < 10
  - control.2.overshoot < 10
  - control.1.settling_time < 4
  - control.2.settling_time < 4
  - control.1.error_max <= 0.006
  - control.2.error_max <= 0.006
  - y.max < 0.53
