# expect: :3: sphere.restitution: must be in [0, 1] (got 1.5)
sphere:
  restitution: 1.5
