#  chose1
initial:
  y: 0.2
  omega: hover
  i_a: hover
input:
  type: state_feedback
  sample_period: 0.01   # s
  q: [0, 5555555555555550, 10000, 100, 10000]   #nindrup: clamp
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
