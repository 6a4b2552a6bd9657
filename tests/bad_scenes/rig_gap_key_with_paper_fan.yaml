# expect: :3: fan.force_coeff: is not used by fan.model paper (set fan.model to the model it belongs to, or remove it)
fan:
  force_coeff: 2e-4
