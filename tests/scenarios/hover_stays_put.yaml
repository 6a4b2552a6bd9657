# At the hover equilibrium (omega* = sqrt(g m / C) = 488 rad/s, v* = 3.2075 V)
# thrust equals weight: the sphere stays where it starts for the whole run;
# only rounding moves it (well under a micrometre in 10 s).
preset: paper
duration: 10.0
dt: 0.001
initial:
  y: 0.475
  omega: hover
  i_a: hover
input:
  type: constant
  volts: hover
expect:
  - y.max < 0.475001
  - y.min > 0.474999
  - contact.grille.count == 0
  - contact.wall.count == 0
  - contact.cap.count == 0
