# expect: :2: duration: must be a number (got 5s)
duration: 5s
