# expect: :3: initial.omega_rate: is not used by motor.model dc (set motor.model to the model it belongs to, or remove it)
initial:
  omega_rate: 100
