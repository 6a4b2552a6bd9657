# expect: :2: dt: must be in [1e-05, 0.01] (got 0x10)
dt: 0x10
