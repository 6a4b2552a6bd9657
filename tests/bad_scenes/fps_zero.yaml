# expect: :3: render.fps: must be > 0 and <= 1000 (got 0)
render:
  fps: 0
