# expect: :6: input.start: must be >= 0 (got -1)
input:
  type: pulse
  width: 1
  level: 3.5
  start: -1
