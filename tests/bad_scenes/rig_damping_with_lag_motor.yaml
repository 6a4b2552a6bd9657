# expect: :4: motor.damping: is not used by motor.model lag (set motor.model to the model it belongs to, or remove it)
preset: floatshield
motor:
  damping: 0.7
