# expect: :2: gravity: must be a finite number (got .nan)
gravity: .nan
