# expect: :3: tube.inner_radius: must be > 0 and <= 100 (got -0.0285)
tube:
  inner_radius: -0.0285
