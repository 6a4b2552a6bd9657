# expect: :4: input.q: must have 4 or 5 entries (got 3)
input:
  type: state_feedback
  q: [1, 10, 1000]
  setpoints: [[0, 0.5]]
