# The PID of scenes/pid_mass_nominal.yaml, tuned for 2 g, on a 2.4 g sphere:
# the design: section gives what the controller believes (its hover
# feed-forward is the 2 g one, 3.2075 V), the rest of the scene is the plant
# (hover needs 3.5137 V).  The integral action takes up the 0.31 V
# difference; compare with scenes/pid_mass_nominal.yaml:
#     levitator run scenes/pid_mass_heavy.yaml --csv heavy.csv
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
sphere:
  mass: 0.0024        # kg, the plant
design:               # what the controller believes
  sphere:
    mass: 0.002       # kg
