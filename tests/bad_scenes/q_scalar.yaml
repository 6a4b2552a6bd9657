# expect: :4: input.q: must be a list of 4 or 5 numbers (got 5)
input:
  type: state_feedback
  q: 5
