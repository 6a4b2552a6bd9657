# The sphere starts at the hover equilibrium half way up the tube: the fan at
# omega* = sqrt(g m / C), the current at b omega* / k and the voltage at
# v* = R i* + k omega*. Any height is an equilibrium (y is a free integrator),
# so the sphere stays where it is.
preset: paper
duration: 10.0
dt: 0.001
initial:
  y: 0.475       # m: the middle of the free travel (1.0 - 2 x 0.025) / 2
  omega: hover
  i_a: hover
input:
  type: constant
  volts: hover   # v* = 3.2075 V
