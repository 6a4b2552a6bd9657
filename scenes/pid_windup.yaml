# Integrator windup: high PID gains lift the sphere from rest on the grille,
# fan stopped, to 0.5 m. The command saturates at 9 V while the fan spins up
# and at 0 V as the sphere shoots up (the derivative on the measured speed),
# so the integral winds up unless anti-windup stops it. Run it both ways and
# compare the overshoot (about 22 % with clamp, 34 % with off):
#   levitator run scenes/pid_windup.yaml
#   levitator run scenes/pid_windup.yaml --set input.anti_windup=off
preset: paper
duration: 10.0
dt: 0.001
seed: 1
initial:
  y: 0.0             # resting on the grille
  omega: 0.0
  i_a: 0.0
input:
  type: pid
  kp: 15.0            # V/m
  ki: 20.0            # V/(m s)
  kd: 5.0             # V s/m
  d_filter: 0.005     # s
  sample_period: 0.01
  anti_windup: clamp  # clamp (conditional integration) | back_calculation | off
  tracking_time: 0.5  # s, for back_calculation
  setpoints: [[0, 0.5]]
sensor:
  period: 0.01
  noise_std: 0.0005
  quantization: 0.001
  range_min: 0.0
  range_max: 1.0
output:
  csv_period: 0.01
