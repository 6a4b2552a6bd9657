# expect: :2: scene: keys must be names
[a, b]: 1
