# expect: :1: YAML syntax error: invalid leading UTF-8 octet
duration: 5
sphere:
  mass: ÿþ
