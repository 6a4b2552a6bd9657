# expect: :4: input.steps: element 1 must be a [t, V] pair of numbers (got a sequence)
input:
  type: steps
  steps: [[0, 3.0, 1]]
