# expect: :3: render.msaa: must be 0, 1, 2 or 4 (got 8)
render:
  msaa: 8
