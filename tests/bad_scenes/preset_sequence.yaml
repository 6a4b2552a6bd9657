# expect: :2: preset: unknown preset; known: paper (got a sequence)
preset: [paper]
