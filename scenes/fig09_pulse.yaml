# Paper Fig. 9: a single pulse above the hover voltage (3.2075 V), from rest
# on the grille. Run with --model nonlinear|linear|paper-linear and overlay
# with `levitator plot` (make figures does this).
preset: paper
duration: 6.0
dt: 0.001
input:
  type: pulse
  base: 3.0
  level: 4.8
  start: 1.0
  width: 0.8
output:
  csv_period: 0.01
