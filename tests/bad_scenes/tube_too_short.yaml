# expect: :3: tube.length: needs tube.length > 2 sphere.radius (got 0.04 <= 2 x 0.025)
tube:
  length: 0.04
