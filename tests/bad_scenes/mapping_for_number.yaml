# expect: :3: sphere.radius: must be a number, not a mapping
sphere:
  radius: {value: 0.025}
