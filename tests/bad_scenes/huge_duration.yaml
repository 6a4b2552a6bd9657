# expect: :2: duration: must be > 0 and <= 1e+06 (got 1e9)
duration: 1e9
