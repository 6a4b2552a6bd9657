# A 12 V command above v_max = 9 V is clipped for as long as it lasts (4 s),
# and at 0 V (from 4 s) the command is inside [0, v_max] again.
preset: paper
duration: 6.0
dt: 0.001
input:
  type: steps
  steps:
    - [0.0, 12.0]
    - [4.0, 0.0]
expect:
  # steps ending at 0.001 .. 3.999 s: 3999 steps of 1 ms (the sample at 0 s
  # ends no step, the one at 4.0 s already has 0 V)
  - saturated.voltage.time >= 3.998
  - saturated.voltage.time <= 4.0
  - saturated.voltage.count == 1
  - saturated.voltage.time over [4.5, 6] == 0
