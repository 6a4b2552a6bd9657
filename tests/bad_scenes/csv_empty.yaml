# expect: bad_scenes/data/empty.csv: input.file: no samples (rows 't,v')
input:
  type: csv
  file: data/empty.csv
