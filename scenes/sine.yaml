# The hovering sphere driven by a small sine on the voltage (0.5 Hz, 50 mV).
preset: paper
duration: 10.0
initial:
  y: 0.3
  omega: hover
  i_a: hover
input:
  type: sine
  offset: hover      # V
  amplitude: 0.05    # V
  frequency: 0.5     # Hz
