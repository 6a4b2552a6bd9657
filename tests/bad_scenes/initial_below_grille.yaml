# expect: :3: initial.y: needs initial.y in [0, tube.length - 2 sphere.radius] = [0, 0.95] (got -0.1)
initial:
  y: -0.1
