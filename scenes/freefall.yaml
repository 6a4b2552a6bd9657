# Fan off: the sphere is dropped from near the top, reaches the terminal speed
# sqrt(g m / B) = 0.935 m/s within a few tenths of a second, lands on the
# grille, bounces (restitution 0.3) and comes to rest.
preset: paper
duration: 3.0
dt: 0.001
initial:
  y: 0.9
input:
  type: constant
  volts: 0.0
