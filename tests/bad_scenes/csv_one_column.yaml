# expect: bad_scenes/data/one_column.csv:1: input.file: expected 't,v' (got 't')
input:
  type: csv
  file: data/one_column.csv
