# FloatShield (preset floatshield: AutomationShield's Arduino air levitation
# shield, fan.model airspeed, motor.model lag, input in percent) at its
# hover point: the ball's law B (a - vy)|a - vy| = m g gives the hover air
# speed a* = sqrt(m g / B) = 9.602 m/s, held by u* = a* / motor.gain = 45 %
# (the lag actuator at rest). With fan.height_decay 0 (the published law)
# any height is an equilibrium: the height integrates the input.
preset: floatshield
duration: 5.0
dt: 0.001
initial:
  y: 0.127         # m: the middle of the 254 mm travel
  airspeed: hover  # a* = 9.602 m/s
input:
  type: constant
  volts: hover     # u* = 45 % (input.volts is in the input's unit)
