# A voltage profile read from a CSV of t,v samples (held between samples).
preset: paper
duration: 8.0
input:
  type: csv
  file: ../data/input_example.csv   # relative to this scene file
  interp: hold
