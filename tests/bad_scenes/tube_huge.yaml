# expect: :3: tube.length: must be > 0 and <= 100 (got 1e300)
tube:
  length: 1e300
