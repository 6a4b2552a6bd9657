# expect: :4: sphere.drag_coeff: fan.model airspeed needs sphere.drag_coeff > 0 (got 0 kg/m): it is the law's force coefficient
preset: floatshield
sphere:
  drag_coeff: 0
