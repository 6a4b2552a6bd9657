# expect: :2: preset: unknown preset; known: paper (got lab)
preset: lab
