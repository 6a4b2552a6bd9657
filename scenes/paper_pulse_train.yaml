# The paper's train of pulses of several operating values (Fig. 7b): the fan
# voltage steps between values around the hover voltage (3.2075 V), and the
# sphere climbs, coasts and sinks in turn.
preset: paper
duration: 16.0
dt: 0.001
input:
  type: pulse_train
  base: 3.0      # V, before the train starts and after it ends
  start: 1.0     # s
  train:         # [duration s, volts]
    - [1.2, 3.45]
    - [1.5, 3.2]
    - [1.0, 3.4]
    - [2.0, 3.0]
    - [0.8, 3.55]
    - [1.5, 3.25]
    - [3.0, 3.0]
