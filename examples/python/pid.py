#!/usr/bin/env python3
"""A PID in Python holding the sphere at a height, stepping the simulation
with the levitator bindings (python/levitator).

    PYTHONPATH=python /usr/bin/python3 examples/python/pid.py [HEIGHT_M]

The law of the built-in PID (input.type pid): sampled every 10 ms, zero-order
hold in between, hover voltage as feed-forward, derivative on the measured
height through a 5 ms filter, conditional integration at the voltage limits.
The gains are those of scenes/pid_setpoints.yaml.  This program reads the
true height (the bindings give the state; add your own sensor model)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import levitator  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "hover.yaml")


def main():
    target = float(sys.argv[1]) if len(sys.argv) > 1 else 0.4   # m
    sim = levitator.Simulation(SCENE, set={"duration": 20, "initial.y": 0.1})
    kp, ki, kd, tf = 3.14, 1.68, 1.86, 0.005    # V/m, V/(m s), V s/m, s
    u0, v_max = 3.207529380855116, 9.0          # V: hover voltage of the paper preset, motor.v_max
    T = 0.01                                    # s, sample period
    every = round(T / sim.dt)
    obs = sim.reset()
    integ = dfilt = 0.0
    y_prev = obs.y
    u = u0
    k = 0
    worst_late = 0.0
    while sim.steps_left > 0:
        if k % every == 0:                      # a sample: measure, compute, hold
            e = target - obs.y
            dfilt = (tf * dfilt - (obs.y - y_prev)) / (tf + T)
            y_prev = obs.y
            u = u0 + kp * e + integ + kd * dfilt
            di = ki * T * e
            if not ((u > v_max and di > 0) or (u < 0 and di < 0)):
                integ += di
        obs = sim.step(u)
        k += 1
        if obs.t >= 15.0:
            worst_late = max(worst_late, abs(obs.y - target))
        if k % 2000 == 0:
            print("t = %5.2f s  y = %.4f m  v = %.3f V" % (obs.t, obs.y, obs.v))
    print("held %.3f m: |y - target| <= %.2f mm over the last 5 s" % (target, worst_late * 1e3))
    return 0 if worst_late < 0.005 else 1


if __name__ == "__main__":
    sys.exit(main())
