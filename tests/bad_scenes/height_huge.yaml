# expect: :3: render.height: must be in [16, 8192] (got 1e9)
render:
  height: 1e9
