# expect: :2: seed: must be an integer (got 1.5)
seed: 1.5
