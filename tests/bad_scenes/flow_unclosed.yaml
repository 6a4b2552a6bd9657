# expect: :3: YAML syntax error: did not find expected ',' or '}'
{duration: 5, dt: 0.001
