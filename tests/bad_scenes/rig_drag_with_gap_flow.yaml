# expect: :4: sphere.drag_coeff: is not used by fan.model gap_flow (set fan.model to the model it belongs to, or remove it)
preset: balltube_tud
sphere:
  drag_coeff: 0.02
