# expect: :4: more than one YAML document; a scene is one mapping
duration: 5
---
dt: 0.001
