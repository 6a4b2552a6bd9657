# expect: :3: sphere.mass: must be in [1e-09, 1000] (got 1e308)
sphere:
  mass: 1e308
