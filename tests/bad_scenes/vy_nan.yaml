# expect: :3: initial.vy: must be a finite number (got .nan)
initial:
  vy: .nan
