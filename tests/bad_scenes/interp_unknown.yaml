# expect: :5: input.interp: must be hold or linear (got cubic)
input:
  type: csv
  file: ../../data/input_example.csv
  interp: cubic
