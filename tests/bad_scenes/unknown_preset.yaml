# expect: :2: preset: unknown preset; known: paper or balltube_tud (got lab)
preset: lab
