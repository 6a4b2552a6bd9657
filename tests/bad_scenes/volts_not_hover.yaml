# expect: :3: input.volts: must be a number or hover (got hoover)
input:
  volts: hoover
