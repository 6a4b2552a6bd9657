# expect: :3: motor.inductance: must be a finite number (got -.inf)
motor:
  inductance: -.inf
