# expect: :7: input.setpoints: height 1.2 m is outside the tube's travel [0, 0.95] m
input:
  type: pid
  setpoints:
    - [0, 0.2]
    - [4, 0.5]
    - [8, 1.2]
