# expect: :3: motor.resistence: unknown key
motor:
  resistence: 5.8
