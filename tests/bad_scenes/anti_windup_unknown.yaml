# expect: :3: input.anti_windup: must be clamp, back_calculation or off (got maybe)
input:
  anti_windup: maybe
