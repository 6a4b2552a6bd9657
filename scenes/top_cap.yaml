# Full voltage: at 9 V the thrust is about 8 times the weight; the sphere
# shoots up at about 2.4 m/s, bounces under the top cap and stays pinned there.
preset: paper
duration: 5.0
dt: 0.001
input:
  type: constant
  volts: 9.0
