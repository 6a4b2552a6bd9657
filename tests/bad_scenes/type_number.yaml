# expect: :3: input.type: must be constant, steps, pulse, pulse_train, ramp, sine, csv, pid, state_feedback, plugin or external (got 3)
input:
  type: 3
