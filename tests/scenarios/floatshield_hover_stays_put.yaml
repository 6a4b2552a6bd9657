# FloatShield (preset floatshield) at its hover point: B a*^2 = m g with
# B = c_d rho A / 2 = 4.0863e-4 kg/m, a* = sqrt(m g / B) = 9.6014 m/s, held
# by u* = 45 %; with the published law (no height decay) any height is an
# equilibrium, and the ball stays where it starts.
preset: floatshield
duration: 5.0
dt: 0.001
initial:
  y: 0.127
  airspeed: hover
input:
  type: constant
  volts: hover
expect:
  - y.max < 0.127001
  - y.min > 0.126999
  - contact.grille.count == 0
  - contact.cap.count == 0
