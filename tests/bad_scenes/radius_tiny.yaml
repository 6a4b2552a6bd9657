# expect: :3: sphere.radius: must be in [1e-06, 10] (got 1e-300)
sphere:
  radius: 1e-300
