#!/usr/bin/env python3
"""A PID height controller for levitator's external input (input.type external).

The same law as examples/controllers/pid_plugin.c and the built-in PID:
    u = u0 + kp e + I + kd D,   e = setpoint - y,
    D = (tf D - (y - y_prev)) / (tf + T)   (filtered derivative of -y),
    I += ki T e unless u is beyond [0, v_max] and the step pushes it further.

Protocol (docs/levitator.1, EXTERNAL CONTROLLERS): the first line on stdin is
    levitator-controller 2 sample_period=0.01 fields=t,y,setpoint,v_prev dt=0.001 v_max=9 v_hover=3.2075... A=...
(input.protocol: 2; protocol 1 has only sample_period and fields) then one
line per sample "t y setpoint v_prev"; answer each with one line holding
the voltage, and flush.  Gains come from the command line:
    pid.py kp=3.14 ki=1.68 kd=1.86 tf=0.005
u0 (the feed-forward, V) and v_max (V) default to the header's v_hover and
v_max (the scene's design model; with protocol 1: 0 and no limit);
u0=... v_max=... on the command line override them.
"""
import sys


def main():
    gains = {"kp": 0.0, "ki": 0.0, "kd": 0.0, "tf": 0.0, "u0": None, "v_max": None}
    for arg in sys.argv[1:]:
        name, _, value = arg.partition("=")
        if name not in gains:
            sys.exit("pid.py: unknown parameter %r (known: %s)" % (name, " ".join(gains)))
        gains[name] = float(value)
    hello = sys.stdin.readline().split()
    if len(hello) < 3 or hello[0] != "levitator-controller" or hello[1] not in ("1", "2"):
        sys.exit("pid.py: not a levitator-controller 1 or 2 handshake: %r" % hello)
    opts = dict(w.split("=", 1) for w in hello[2:] if "=" in w)
    T = float(opts["sample_period"])
    # the facts of protocol 2 (the scene's design model) unless given;
    # protocol 1 has none: no feed-forward, no limit
    for name, fact, old in (("u0", "v_hover", 0.0), ("v_max", "v_max", float("inf"))):
        if gains[name] is None:
            gains[name] = float(opts[fact]) if fact in opts else old
    kp, ki, kd, tf = gains["kp"], gains["ki"], gains["kd"], gains["tf"]
    u0, v_max = gains["u0"], gains["v_max"]
    integ = dfilt = 0.0
    y_prev = None
    out = sys.stdout
    for line in sys.stdin:
        t, y, sp, v_prev = (float(f) for f in line.split()[:4])
        e = sp - y
        if y_prev is None:
            y_prev = y
        dfilt = (tf * dfilt - (y - y_prev)) / (tf + T)
        y_prev = y
        u = u0 + kp * e + integ + kd * dfilt
        di = ki * T * e
        if not ((u > v_max and di > 0.0) or (u < 0.0 and di < 0.0)):
            integ += di
        out.write("%.17g\n" % u)
        out.flush()


if __name__ == "__main__":
    main()
