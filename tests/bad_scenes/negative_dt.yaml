# expect: :2: dt: must be in [1e-05, 0.01] (got -0.001)
dt: -0.001
