# expect: :4: input.steps: element 2: must be finite numbers (got .nan)
input:
  type: steps
  steps: [[0, 3.0], [1, .nan]]
