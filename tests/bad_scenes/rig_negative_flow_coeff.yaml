# expect: :4: fan.flow_coeff: must be > 0 (got -1e-5)
preset: balltube_tud
fan:
  flow_coeff: -1e-5
