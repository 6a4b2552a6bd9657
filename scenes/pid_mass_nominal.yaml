# The PID of scenes/pid_setpoints.yaml, tuned for the paper's 2 g sphere,
# on the nominal plant: the controller's model and the plant agree.  Its
# pair, scenes/pid_mass_heavy.yaml, puts the same controller on a 2.4 g
# sphere; sweeps/pid_mass_robust.yaml tests it from 1.6 to 2.4 g.
preset: paper
duration: 12.0
dt: 0.001
seed: 1
initial:
  y: 0.2
  omega: hover
  i_a: hover
input:
  type: pid
  kp: 3.14            # V/m
  ki: 1.68            # V/(m s)
  kd: 1.86            # V s/m
  d_filter: 0.005     # s
  sample_period: 0.01 # s
  anti_windup: clamp
  setpoints: [[0, 0.2], [4, 0.5]]
output:
  csv_period: 0.01
