# Model mismatch, part 1 of 2: a PID tuned on the paper's law (thrust C w^2
# and drag -B|vy|vy; the gains of scenes/pid_setpoints.yaml, from the
# linearized loop), run on that same law. Part 2, scenes/mismatch_gap_flow.yaml,
# runs the same controller on the gap-flow law with the same hover point.
# Sweep: scenes/mismatch.sweep.yaml. README, "Model mismatch".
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
sensor:
  period: 0.01        # s
  noise_std: 0.001    # m
  quantization: 0.001 # m
  range_min: 0.0
  range_max: 1.0
output:
  csv_period: 0.01
