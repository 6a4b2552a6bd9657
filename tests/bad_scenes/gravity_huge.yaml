# expect: :2: gravity: must be in [0, 1000] (got 1e6)
gravity: 1e6
