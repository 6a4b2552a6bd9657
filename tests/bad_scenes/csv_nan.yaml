# expect: bad_scenes/data/nan.csv:3: input.file: not a finite number: 'nan'
input:
  type: csv
  file: data/nan.csv
