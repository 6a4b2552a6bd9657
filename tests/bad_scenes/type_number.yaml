# expect: :3: input.type: must be constant, steps, pulse, pulse_train, ramp, sine, csv, pid, state_feedback, plugin, external or log (got 3)
input:
  type: 3
