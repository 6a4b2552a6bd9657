# expect: :3: YAML syntax error: found character that cannot start any token
motor:
	k: 0.004
