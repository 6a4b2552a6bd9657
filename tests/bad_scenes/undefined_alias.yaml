# expect: :2: YAML syntax error: found undefined alias
duration: *nothing
