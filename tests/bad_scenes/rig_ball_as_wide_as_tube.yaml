# expect: :4: sphere.radius: needs sphere.radius < tube.inner_radius (got 0.0322 >= 0.0322)
preset: balltube_tud
sphere:
  radius: 0.0322       # m: the tube's inner radius
