# expect: bad_scenes/data/nothing_here.csv': No such file or directory
input:
  type: csv
  file: data/nothing_here.csv
