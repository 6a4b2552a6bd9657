# The paper's test pulse: 3.0 V (thrust 0.87 of the weight: on the grille),
# 3.5 V from 1 to 3 s ((3.5 / 3.2075)^2 = 1.19 of the weight: it lifts), then
# 3.0 V again: it falls back and rests on the grille.
preset: paper
duration: 10.0
dt: 0.001
input:
  type: pulse
  base: 3.0
  level: 3.5
  start: 1.0
  width: 2.0
expect:
  - y.max over [0, 1] < 0.000001
  # lifted: a net 0.19 g upward for about 2 s minus the spin-up (0.18 s)
  - y.max > 0.2
  - contact.cap.count == 0
  # back on the grille and at rest at the end
  - contact.grille.time over [9, 10] > 0.99
  - y.final < 0.000001
