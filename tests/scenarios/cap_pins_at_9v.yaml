# At the full 9 V the fan settles at omega = k V / (R b + k^2) = 152.1 rad/s/V
# x 9 V = 1369 rad/s (R = 5.8 ohm, k = 3.8 mV s, b = 1.82 uN m s), a thrust
# C omega^2 = (1369 / 488)^2 = 7.9 times the weight: the sphere rises within
# about a second (motor time constant J / (b + k^2 / R) = 0.18 s) and stays
# pinned under the cap at y = tube length - diameter = 1.0 - 0.05 = 0.95 m.
preset: paper
duration: 5.0
dt: 0.001
input:
  type: constant
  volts: 9.0
expect:
  - contact.cap.count >= 1
  # pinned: the lowest point stays within 0.1 mm of 0.95 m from 3 s on
  - y.min over [3, 5] > 0.9499
  # every step of [3, 5] s in contact: 2000 steps, plus the step ending at 3 s
  - contact.cap.time over [3, 5] > 1.999
  - contact.wall.count == 0
  - saturated.voltage.time == 0
