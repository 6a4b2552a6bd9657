# PID on FloatShield (the gains of scenes/floatshield_pid.yaml, from its
# linearization G(s) = 0.8909 / (s (s + 2.043)^2) m per %): the 50 -> 150 mm
# and 150 -> 80 mm steps overshoot by less than 25 % and settle into the 2 %
# band (2 mm and 1.4 mm, against the sensor's 1.5 mm noise) within 14 s; the
# input (0 .. 100 %) never saturates and the ball touches neither end.
preset: floatshield
duration: 32.0
dt: 0.001
seed: 1
initial:
  y: 0.05
  airspeed: hover
input:
  type: pid
  kp: 30.0
  ki: 8.0
  kd: 20.0
  d_filter: 0.03
  sample_period: 0.025
  anti_windup: clamp
  setpoints: [[0, 0.05], [2, 0.15], [17, 0.08]]
expect:
  - control.1.overshoot < 25
  - control.1.settling_time < 14
  - control.2.overshoot < 25
  - control.2.settling_time < 14
  - saturated.voltage.count == 0
  - contact.grille.count == 0
  - contact.cap.count == 0
