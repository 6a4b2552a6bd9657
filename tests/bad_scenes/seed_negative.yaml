# expect: :2: seed: must be >= 0 (got -1)
seed: -1
