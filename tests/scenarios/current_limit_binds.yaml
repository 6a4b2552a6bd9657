# The driver limits the current to 0.4 A: at 9 V the motor would draw the stall
# current 9 / 5.8 = 1.55 A at start and b omega / k = 0.65 A at its 9 V speed,
# so the limit binds the whole time the command is high.  The limited speed
# k i_max / b = 836 rad/s still gives (836 / 488)^2 = 2.9 times the weight:
# the sphere reaches the cap anyway.
preset: paper
duration: 6.0
dt: 0.001
motor:
  i_max: 0.4
input:
  type: steps
  steps:
    - [0.0, 12.0]
    - [4.0, 0.0]
expect:
  - saturated.current.time over [0, 4] > 3.9
  - contact.cap.count >= 1
  # with 0 V from 4 s the fan brakes and the sphere falls back to the grille
  - contact.grille.time over [5.5, 6] > 0.49
