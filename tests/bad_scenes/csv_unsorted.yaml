# expect: bad_scenes/data/unsorted.csv:4: input.file: times must be non-decreasing (got 1 after 2)
input:
  type: csv
  file: data/unsorted.csv
