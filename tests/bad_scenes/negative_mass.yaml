# expect: negative_mass.yaml:4: sphere.mass: must be in [1e-09, 1000] (got -0.002)
preset: paper
sphere:
  mass: -0.002
