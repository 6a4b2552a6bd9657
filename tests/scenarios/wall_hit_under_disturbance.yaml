# A lateral random force of 10 mN per axis (half the weight m g = 19.6 mN),
# redrawn every 50 ms, on a sphere hovering at mid tube: a = F / m = 5 m/s^2
# moves it across the radial play (a few mm) within a fraction of a second, so
# it hits the wall; vertically the hover is untouched (the force is horizontal).
preset: paper
duration: 5.0
dt: 0.001
seed: 7
initial:
  y: 0.475
  omega: hover
  i_a: hover
input:
  type: constant
  volts: hover
disturbance:
  force_std: 0.01
  interval: 0.05
expect:
  - contact.wall.count >= 1
  - contact.wall.time > 0.1
  # no vertical motion to speak of: within 0.1 mm of the start
  - y.max < 0.4751
  - y.min > 0.4749
  - contact.grille.count == 0
