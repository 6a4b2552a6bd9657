# expect: :3: render.camera: must be split, track or wide (got fisheye)
render:
  camera: fisheye
