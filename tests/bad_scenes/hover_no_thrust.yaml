# expect: :5: initial.omega: hover needs fan.thrust_coeff > 0 (got 0)
fan:
  thrust_coeff: 0
initial:
  omega: hover
