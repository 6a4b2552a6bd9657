# The PID of scenes/pid_setpoints.yaml as a Python process (pid.py) speaking
# the line protocol on its stdin/stdout: the sphere climbs 0.2 -> 0.5 m and
# comes down to 0.3 m with a noisy, quantized height sensor.  Run from the
# repository root:
#     build/levitator run examples/controllers/pid_external.yaml --csv pid.csv
preset: paper
duration: 24.0
dt: 0.001
seed: 1
initial:
  y: 0.2
  omega: hover
  i_a: hover
input:
  type: external
  # runs in this folder; the feed-forward u0 and v_max come from the
  # protocol 2 header (v_hover, v_max of the scene), not from this file
  command: [/usr/bin/python3, pid.py, kp=3.14, ki=1.68, kd=1.86, tf=0.005]
  protocol: 2         # the header carries the scene's facts
  timeout: 5.0        # s, the longest wait for one answer
  sample_period: 0.01 # s
  setpoints: [[0, 0.2], [8, 0.5], [16, 0.3]]
sensor:               # time-of-flight-like height sensor
  period: 0.01        # s
  noise_std: 0.001    # m
  quantization: 0.001 # m
  range_min: 0.0
  range_max: 1.0
output:
  csv_period: 0.01
