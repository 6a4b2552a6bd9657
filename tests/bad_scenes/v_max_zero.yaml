# expect: :3: motor.v_max: must be > 0 and <= 1000 (got 0)
motor:
  v_max: 0
