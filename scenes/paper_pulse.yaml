# The paper's single test pulse (Fig. 7a): the fan runs just below the hover
# speed (3.0 V: the sphere rests on the grille), a pulse slightly above it
# (3.5 V) lifts the sphere, and back at 3.0 V it sinks to the grille again.
# Compare with the linearized models: levitator run ... --model linear.
preset: paper
duration: 10.0
dt: 0.001
input:
  type: pulse
  base: 3.0      # V, below hover (3.2075 V)
  level: 3.5     # V, above hover
  start: 1.0     # s
  width: 2.0     # s
