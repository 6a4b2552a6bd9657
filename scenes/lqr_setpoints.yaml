# State feedback: discrete LQR with integral action, designed at load time on
# the correct linearization at hover (quasi-static current, see control.h),
# discretized at the sample period; a Luenberger observer (poles
# observer_speed times faster) estimates [omega, y, vy] from the height alone.
# The setpoint enters the proportional term with a weight b chosen at design
# so the integrator's reference zero cancels the slowest closed-loop pole
# (b = 0.795 here): about 5 % overshoot for the 0.3 m steps instead of 15 %.
# Same schedule as pid_setpoints.yaml: 0.2 -> 0.5 -> 0.3 m.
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
  sample_period: 0.01   # s
  q: [0, 0, 10000, 100, 20000]   # weights on [i_a, omega, y, vy, integral of y error]
  r: 1.0                # 1/V^2
  observer_speed: 3
  anti_windup: clamp
  setpoints: [[0, 0.2], [8, 0.5], [16, 0.3]]
sensor:
  period: 0.01
  noise_std: 0.001
  quantization: 0.001
  delay: 0.0
  range_min: 0.0
  range_max: 1.0
output:
  csv_period: 0.01
