# expect: :3: input.volts: must be a finite number (got -.inf)
input:
  volts: -.inf
