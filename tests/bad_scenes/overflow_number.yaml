# expect: :2: duration: must be a finite number (got 1e400)
duration: 1e400
