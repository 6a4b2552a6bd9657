# expect: :4: input.steps: must be a list of [t, V] pairs (got a mapping)
input:
  type: steps
  steps: {0: 3.0}
