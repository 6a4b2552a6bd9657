# expect: :3: fan.height_decay: is not used by fan.model paper (set fan.model to the model it belongs to, or remove it)
fan:
  height_decay: 1.0
