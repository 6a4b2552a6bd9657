# expect: :3: input.type: must be constant, steps, pulse, pulse_train, ramp, sine, csv, pid or state_feedback (got 3)
input:
  type: 3
