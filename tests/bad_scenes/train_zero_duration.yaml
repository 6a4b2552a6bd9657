# expect: :4: input.train: element 2: duration must be > 0 (got 0)
input:
  type: pulse_train
  train: [[1, 3.5], [0, 3.0]]
