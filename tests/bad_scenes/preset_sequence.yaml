# expect: :2: preset: unknown preset; known: paper, balltube_tud or floatshield (got a sequence)
preset: [paper]
