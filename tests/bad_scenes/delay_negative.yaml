# expect: :3: sensor.delay: must be >= 0 (got -0.01)
sensor:
  delay: -0.01
