# expect: :2: motor: must be a mapping of motor.* keys (got 5)
motor: 5
