# expect: :5: input.setpoints: element 3: times must be non-decreasing (got 1 after 2)
input:
  type: pid
  kp: 10
  setpoints: [[0, 0.3], [2, 0.5], [1, 0.4]]
