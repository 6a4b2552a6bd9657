# expect: :3: input.type: input.type pulse needs input.width > 0 (got 0)
input:
  type: pulse
  level: 9
