# expect: :2: duration: must be a number (got null)
duration:
