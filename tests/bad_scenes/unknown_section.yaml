# expect: :2: motors: unknown key
motors:
  k: 0.004
