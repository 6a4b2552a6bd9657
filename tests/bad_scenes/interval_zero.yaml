# expect: :4: disturbance.interval: must be > 0 (got 0)
disturbance:
  force_std: 0.001
  interval: 0
