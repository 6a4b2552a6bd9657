# expect: :3: input.type: input.type csv needs input.file
input:
  type: csv
