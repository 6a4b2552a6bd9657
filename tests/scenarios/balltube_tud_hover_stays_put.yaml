# The TU Dresden ball in tube (gap-flow law, PT2 motor) started at its hover
# point omega* = A_gap sqrt(m g / k_L) / k_V = 472.708 rad/s, v* = omega*/k_s
# = 7.50149 V, omega' = 0: it is an equilibrium at any height, so the ball
# stays at 0.72 m (within 0.1 mm) and touches nothing.
preset: balltube_tud
duration: 10.0
dt: 0.001
initial:
  y: 0.72
  omega: hover
input:
  type: constant
  volts: hover
expect:
  - y.max < 0.7201
  - y.min > 0.7199
  - contact.grille.count == 0
  - contact.cap.count == 0
