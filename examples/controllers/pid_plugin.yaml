# The PID of scenes/pid_setpoints.yaml as a C plugin (pid_plugin.c, built by
# `make examples`): the sphere climbs 0.2 -> 0.5 m and comes down to 0.3 m
# with a noisy, quantized height sensor.  Run from the repository root:
#     make examples && build/levitator run examples/controllers/pid_plugin.yaml --csv pid.csv
preset: paper
duration: 24.0
dt: 0.001
seed: 1
initial:
  y: 0.2
  omega: hover
  i_a: hover
input:
  type: plugin
  library: ../../build/examples/controllers/pid_plugin.so   # relative to this file
  # u0 and v_max default to the facts (LevCtrlFacts: v_hover, v_max of the
  # scene); `u0: hover` would say the same in params
  params: {kp: 3.14, ki: 1.68, kd: 1.86, tf: 0.005}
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
