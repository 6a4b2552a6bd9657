# A slow voltage ramp through the hover voltage: the sphere leaves the grille
# when the thrust passes the weight and accelerates upward.
preset: paper
duration: 8.0
input:
  type: ramp
  from: 2.8       # V
  to: 3.4         # V
  start: 1.0      # s
  duration: 6.0   # s
