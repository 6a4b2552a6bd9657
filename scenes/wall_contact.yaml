# Turbulence: a seeded lateral force (standard deviation 10 mN per horizontal
# axis, half the weight, redrawn every 50 ms) pushes the hovering sphere into
# the tube wall, where it rubs and rolls. Also the physics benchmark scene.
preset: paper
duration: 60.0
dt: 0.001
seed: 7
initial:
  y: 0.475
  omega: hover
  i_a: hover
input:
  type: constant
  volts: hover
disturbance:
  force_std: 0.01   # N
  interval: 0.05    # s
render:
  chart:
    left: radial   # the centre's offset from the axis: 3.5 mm of play to the wall
