# expect: :6: input.steps: element 2: times must be strictly increasing (got 1 after 2)
input:
  type: steps
  steps:
    - [2, 3]
    - [1, 4]
