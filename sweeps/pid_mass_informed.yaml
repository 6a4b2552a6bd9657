# The sweep of sweeps/pid_mass_robust.yaml with the controller told every
# mass (applies_to: both: each sample changes the plant and the design
# model, so the hover feed-forward is always exact).  This is what every
# sweep over sphere.mass did before the design model was separated: it
# tests a controller that knows the true mass.
scene: ../scenes/pid_mass_nominal.yaml
samples:
  count: 20
  seed: 1
  applies_to: both
  keys:
    sphere.mass: {uniform: [0.0016, 0.0024]}
