# expect: :4: render.msaa: must be 0, 1, 2 or 4 (got 3)
render:
  width: 320
  msaa: 3
