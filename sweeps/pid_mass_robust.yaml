# A robustness sweep: the PID of
# scenes/pid_mass_nominal.yaml, tuned for the 2 g sphere, on 20 plants with a
# sphere mass drawn uniformly from 1.6 to 2.4 g.  samples: perturb the plant
# only (applies_to: plant, the default): the controller keeps its 2 g design
# (hover feed-forward 3.2075 V), as a real controller would.  Compare with
# sweeps/pid_mass_informed.yaml, where the controller is told every mass:
#     levitator sweep sweeps/pid_mass_robust.yaml --out robust
#     levitator sweep sweeps/pid_mass_informed.yaml --out informed
# and control.1.* (the 0.2 -> 0.5 m step at 4 s) in DIR/summary.csv.
scene: ../scenes/pid_mass_nominal.yaml
samples:
  count: 20
  seed: 1
  applies_to: plant
  keys:
    sphere.mass: {uniform: [0.0016, 0.0024]}
