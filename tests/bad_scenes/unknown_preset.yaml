# expect: :2: preset: unknown preset; known: paper, balltube_tud or floatshield (got lab)
preset: lab
