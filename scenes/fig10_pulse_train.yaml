# Paper Fig. 10: a pulse train of several levels around the hover voltage
# (3.2075 V), from rest on the grille.
preset: paper
duration: 10.0
dt: 0.001
input:
  type: pulse_train
  base: 3.0
  start: 1.0
  train: [[1.0, 3.7], [1.0, 3.1], [1.0, 3.9], [1.5, 3.0], [0.8, 4.9]]
output:
  csv_period: 0.01
