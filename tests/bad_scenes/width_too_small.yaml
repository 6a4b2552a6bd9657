# expect: :3: render.width: must be in [16, 8192] (got 10)
render:
  width: 10
