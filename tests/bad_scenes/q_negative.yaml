# expect: :4: input.q: element 3 must be in [0, 1e+12] (got -1)
input:
  type: state_feedback
  q: [1, 1, -1, 1]
  r: 1
  setpoints: [[0, 0.3]]
