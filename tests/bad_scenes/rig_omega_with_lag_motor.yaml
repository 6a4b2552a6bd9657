# expect: :4: initial.omega: is not used by motor.model lag (set motor.model to the model it belongs to, or remove it)
preset: floatshield
initial:
  omega: 300
