# expect: :4: motor.u_offset: is not used by motor.model pt2 (set motor.model to the model it belongs to, or remove it)
preset: balltube_tud
motor:
  u_offset: 5
