# expect: :4: input.frequency: must be >= 0 (got -1)
input:
  type: sine
  frequency: -1
