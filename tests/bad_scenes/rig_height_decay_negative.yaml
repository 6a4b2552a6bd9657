# expect: :4: fan.height_decay: must be in [0, 1000] (got -2)
preset: floatshield
fan:
  height_decay: -2
