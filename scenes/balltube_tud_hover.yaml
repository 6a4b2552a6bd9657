# The TU Dresden ball in tube (preset balltube_tud) at its hover point: the
# gap-flow law k_L s|s| = m g with s = k_V omega* / A_gap, so
#   omega* = A_gap sqrt(m g / k_L) / k_V = 472.71 rad/s (75.2 rev/s),
#   v*     = omega* / k_s = 7.5015 V,
# the PT2 motor at rest (omega' = 0). Any height is an equilibrium.
preset: balltube_tud
duration: 10.0
dt: 0.001
initial:
  y: 0.72        # m: the middle of the free travel (1.5 - 2 x 0.030) / 2
  omega: hover
input:
  type: constant
  volts: hover   # v* = 7.5015 V
