# expect: data/bad_number.csv:4: input.file: not a number: 'abc'
input:
  type: csv
  file: data/bad_number.csv
