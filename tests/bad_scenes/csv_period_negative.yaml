# expect: :3: output.csv_period: must be >= 0 (got -0.01)
output:
  csv_period: -0.01
