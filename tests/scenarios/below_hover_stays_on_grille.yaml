# 3.0 V is below the hover voltage 3.2075 V: the fan's thrust is
# (3.0 / 3.2075)^2 = 0.87 of the weight (thrust ~ omega^2 ~ V^2 at steady
# state), so the sphere never leaves the grille.
preset: paper
duration: 5.0
dt: 0.001
input:
  type: constant
  volts: 3.0
expect:
  # resting on the grille: y within the contact's micrometre-scale penetration
  - y.max < 0.000001
  - contact.grille.time > 4.99
  - contact.cap.count == 0
