# expect: :4: motor.resistance: is not used by motor.model pt2 (set motor.model to the model it belongs to, or remove it)
preset: balltube_tud
motor:
  resistance: 5.8
