# expect: :4: YAML syntax error: did not find expected key
motor:
  k: 0.004
 bad: 1
