#!/usr/bin/env python3
"""Identify the fan motor from a simulated voltage step (needs numpy:
Debian's python3-numpy), with the levitator bindings.

    PYTHONPATH=python /usr/bin/python3 examples/python/identify_motor.py

From rest, hold V = 3 V for 2 s and record omega(t).  The armature's
electrical pole (R/L = 5800 1/s) has died out after a millisecond, so the
response is first order,  omega(t) = K V (1 - exp(-t / tau)),  with
    K   = k / (R b + k^2)         (DC gain, rad/s per V)
    tau = 1 / (b/J + k^2/(J R))   (the slow pole of the quasi-static model)
which for the paper preset are 152.13 rad/s/V and 0.18344 s.  The fit:
K from the final value, tau by least squares on log(1 - omega / omega_ss)
over the rise (numpy.polyfit).  The sphere stays on the grille at 3 V (below
hover, 3.21 V), so the fan load is the motor's own."""
import os
import sys

try:
    import numpy as np
except ImportError:
    print("identify_motor.py: needs numpy (apt-get install python3-numpy)", file=sys.stderr)
    sys.exit(0)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import levitator  # noqa: E402

SCENE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenes", "hover.yaml")


def main():
    V = 3.0
    sim = levitator.Simulation(SCENE, set={"duration": 2.0, "initial.y": 0.0,
                                           "initial.omega": 0.0, "initial.i_a": 0.0})
    obs = sim.reset()
    t, w = [obs.t], [obs.omega]
    while sim.steps_left > 0:
        obs = sim.step(V)
        t.append(obs.t)
        w.append(obs.omega)
    t, w = np.array(t), np.array(w)
    w_ss = w[t > 1.8].mean()                      # 10 tau: within 2e-5 of the final value
    K = w_ss / V
    rise = (t > 0.005) & (w < 0.95 * w_ss)        # after the electrical transient
    slope, _ = np.polyfit(t[rise], np.log(1.0 - w[rise] / w_ss), 1)
    tau = -1.0 / slope
    print("DC gain K = %.2f rad/s/V (model 152.13), time constant tau = %.4f s (model 0.1834)"
          % (K, tau))
    return 0 if abs(K / 152.13 - 1) < 0.01 and abs(tau / 0.18344 - 1) < 0.01 else 1


if __name__ == "__main__":
    sys.exit(main())
