# PID on the TU Dresden ball in tube (the gains of scenes/balltube_tud_pid.yaml,
# from its linearization, crossover near 1.3 rad/s): the 0.3 -> 0.8 m step
# settles into the 2 % band within 9 s with less than 30 % overshoot, and the
# supply (12 V) never saturates.
preset: balltube_tud
duration: 20.0
dt: 0.001
seed: 1
initial:
  y: 0.3
  omega: hover
input:
  type: pid
  kp: 8.0
  ki: 3.0
  kd: 4.0
  d_filter: 0.02
  sample_period: 0.01
  anti_windup: clamp
  setpoints: [[0, 0.3], [5, 0.8]]
sensor:
  period: 0.01
  noise_std: 0.001
  quantization: 0.001
  range_min: 0.0
  range_max: 1.5
expect:
  - control.1.overshoot < 30
  - control.1.settling_time < 9
  - saturated.voltage.count == 0
  - contact.cap.count == 0
