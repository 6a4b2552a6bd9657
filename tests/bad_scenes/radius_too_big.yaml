# expect: :3: sphere.radius: needs sphere.radius < tube.inner_radius (got 0.03 >= 0.0285)
sphere:
  radius: 0.03
