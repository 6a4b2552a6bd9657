# expect: :3: render.width: must be an integer (got 640.5)
render:
  width: 640.5
