# expect: :3: initial.omega: must be a number or hover (got hovering)
initial:
  omega: hovering
