# Fan off, dropped from 0.9 m at rest: quadratic drag gives the terminal speed
# vt = sqrt(g m / B) = 0.935 m/s and y(t) = 0.9 - (vt^2 / g) ln cosh(g t / vt)
# with vt^2 / g = 0.0891 m.  y(0.6 s) = 0.4007 m; the drop reaches 0.9 m at
# t = 1.029 s (without drag it would take sqrt(2 0.9 / g) = 0.43 s).
preset: paper
duration: 2.0
dt: 0.001
initial:
  y: 0.9
  omega: 0
  i_a: 0
input:
  type: constant
  volts: 0.0
expect:
  - y.max over [0.6, 0.6] > 0.398
  - y.max over [0.6, 0.6] < 0.403
  # at terminal speed 0.3 s later: 0.935 m/s x 0.3 s = 0.28 m lower
  - y.max over [0.9, 0.9] > 0.116
  - y.max over [0.9, 0.9] < 0.125
  # the landing time with drag
  - contact.grille.count over [0, 1.02] == 0
  - contact.grille.count over [1.02, 1.04] >= 1
  # restitution 0.3: it bounces a few times and rests
  - contact.grille.count >= 3
  - contact.grille.time over [1.5, 2] > 0.49
