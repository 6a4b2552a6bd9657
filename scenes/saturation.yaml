# Saturation: the command asks for 12 V (applied: v_max = 9 V) and the driver
# limits the current to 0.4 A, so the fan spins up slower and tops out where
# k i_max = b omega; the sphere still reaches the cap.
preset: paper
duration: 6.0
dt: 0.001
motor:
  i_max: 0.4     # A
input:
  type: steps
  steps:         # [t s, volts]
    - [0.0, 12.0]
    - [4.0, 0.0]
render:
  chart:
    right_range: [0, 13]   # V: the 12 V command above the 9 V applied
