# expect: :2: preset: unknown preset; known: paper or balltube_tud (got a sequence)
preset: [paper]
