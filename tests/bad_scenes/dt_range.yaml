# expect: :3: dt: must be in [1e-05, 0.01] (got 0.05)
duration: 5
dt: 0.05
