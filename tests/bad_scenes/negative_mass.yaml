# expect: negative_mass.yaml:4: sphere.mass: must be > 0 (got -0.002)
preset: paper
sphere:
  mass: -0.002
