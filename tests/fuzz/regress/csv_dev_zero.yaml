input:
  type: csv
  file: /dev/zero
