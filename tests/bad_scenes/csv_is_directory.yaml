# expect: :4: input.file: cannot read 'tests/bad_scenes/data': Is a directory
input:
  type: csv
  file: data
