# expect: :3: input.type: input.type pid needs a non-empty input.setpoints
input:
  type: pid
  kp: 40
