# Model mismatch as a sweep (levitator sweep sweeps/mismatch.yaml --out DIR):
# the PID of scenes/mismatch_paper.yaml, tuned on the paper's law, on both
# laws of the air and at three proportional gains around the tuned 3.14 V/m,
# three sensor-noise seeds each: 2 x 3 x 3 = 18 cases. The paper preset's
# fan.flow_coeff and fan.force_coeff default to the values that share the
# paper's hover point (k_L = C A_gap^2 / k_V^2, scenes/mismatch_gap_flow.yaml
# writes them out), so `fan.model: gap_flow` alone switches the law.
# Compare control.1.overshoot, control.1.settling_time (the 0.2 -> 0.5 m step
# at 8 s) and y.max per
# fan.model in DIR/summary.csv.
scene: ../scenes/mismatch_paper.yaml
set: {duration: 16}
grid:
  fan.model: [paper, gap_flow]
  input.kp: [2.0, 3.14, 5.0]
seeds: [1, 2, 3]
