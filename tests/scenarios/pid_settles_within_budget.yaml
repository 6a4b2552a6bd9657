# The PID of scenes/pid_setpoints.yaml: steps 0.2 -> 0.5 -> 0.3 m every 8 s.
# The budget: each step settles (2 % band) before the next setpoint comes,
# within 8 s, and the steady-state error stays inside the sensor's 1 mm
# quantization plus its 1 mm noise.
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
  kp: 3.14
  ki: 1.68
  kd: 1.86
  d_filter: 0.005
  sample_period: 0.01
  anti_windup: clamp
  setpoints: [[0, 0.2], [8, 0.5], [16, 0.3]]
sensor:
  period: 0.01
  noise_std: 0.001
  quantization: 0.001
  range_min: 0.0
  range_max: 1.0
expect:
  - control.1.settling_time < 8
  - control.2.settling_time < 8
  - control.1.steady_state_error < 0.002
  - control.1.steady_state_error > -0.002
  - control.2.steady_state_error < 0.002
  - control.2.steady_state_error > -0.002
  # 0.3 m steps in a 0.95 m travel: never at the grille or the cap
  - contact.grille.count == 0
  - contact.cap.count == 0
