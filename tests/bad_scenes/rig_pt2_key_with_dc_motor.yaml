# expect: :4: motor.time_constant: is not used by motor.model dc (set motor.model to the model it belongs to, or remove it)
motor:
  model: dc
  time_constant: 0.25   # s: a PT2 key
