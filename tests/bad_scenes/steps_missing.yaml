# expect: :3: input.type: input.type steps needs a non-empty input.steps
input:
  type: steps
