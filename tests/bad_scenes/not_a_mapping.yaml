# expect: :2: a scene must be a mapping of keys (got a sequence)
- duration: 5
