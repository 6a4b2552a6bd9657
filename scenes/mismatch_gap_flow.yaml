# Model mismatch, part 2 of 2: the PID of scenes/mismatch_paper.yaml (tuned on
# the paper's law) run on the gap-flow law, F = k_L s|s| with
# s = (k_V w - A_ball vy) / A_gap, with coefficients that share the paper's
# hover point: C w*^2 = k_L (k_V w*/A_gap)^2 holds for every w when
#   k_L = C A_gap^2 / k_V^2
#       = 8.24e-8 N s^2 x (5.88263e-4 m^2)^2 / (9.99800e-6 m^3/rad)^2
#       = 2.85262e-4 N s^2/m^2,
# A_gap = pi (0.0285^2 - 0.025^2) m^2, k_V the TU Dresden rig's (PyMoskito's
# 6.28192637773e-5 m^3 per revolution / 2 pi). The thrust of a ball at rest is
# the same; what differs is the speed dependence: the gap law damps the ball
# with dvy'/dvy = -7.90 1/s at hover where the paper's quadratic drag has 0.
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
fan:
  model: gap_flow
  flow_coeff: 9.99799635155e-6   # m^3/rad
  force_coeff: 2.85262485534e-4  # N s^2/m^2
