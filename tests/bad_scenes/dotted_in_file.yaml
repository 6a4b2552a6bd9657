# expect: :2: motor.k: unknown key (in a file, nest it: motor: {k: ...})
motor.k: 0.004
