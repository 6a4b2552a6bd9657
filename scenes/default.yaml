# The demo, moving through all of its 6 s: the sphere rests on the fan
# grille; a 3.8 V pulse spins the fan up and the air lifts it; at 3.21 V
# (just above the 3.2075 V that holds it) it floats and drifts slowly up the
# tube; a 4.2 V kick sends it to the top cap; the fan is switched off and the
# sphere falls the whole tube, bounces on the grille and comes to rest.
preset: paper
duration: 6.0
dt: 0.001
input:
  type: pulse_train
  train:         # [duration s, volts], one after the other from t = 0
    - [0.5, 0.0]   # on the grille
    - [1.2, 3.8]   # lift: about 400 mm by 1.7 s
    - [2.2, 3.21]  # float, drifting up to about 750 mm
    - [0.5, 4.2]   # kick: hits the cap at 4.36 s
    - [1.6, 0.0]   # off: falls, lands at 5.6 s, bounces
