# expect: :3: render.fps: must be in [0.1, 1000] (got 0)
render:
  fps: 0
