# expect: :3: motor.k: must be a number, not a string (got "0.004")
motor:
  k: "0.004"
