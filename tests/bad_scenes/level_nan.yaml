# expect: :5: input.level: must be a finite number (got .nan)
input:
  type: pulse
  width: 1
  level: .nan
