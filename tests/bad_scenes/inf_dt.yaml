# expect: :2: dt: must be a finite number (got .inf)
dt: .inf
