# expect: :4: initial.z: needs hypot(initial.x, initial.z) <= tube.inner_radius - sphere.radius
initial:
  x: 0.003
  z: 0.003
