"""The Python bindings (python/levitator): import, reset/step, equality with
the command line's CSV, exception messages.  Run by tests/cli/test_python.sh
as  PYTHONPATH=python /usr/bin/python3 tests/python/test_levitator.py LEV"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import levitator

LEV = os.environ.get("LEV", "build/levitator")


def fmt_fixed(x, decimals):
    """The CLI CSV's number format (lev_fmt_fixed in src/run/run_csv.c):
    |x| 10^d rounded half up by adding 0.5 and truncating, in doubles."""
    if not math.isfinite(x) or abs(x) * 10.0 ** decimals >= 9e15:
        return "%.17g" % x
    q = int(abs(x) * 10.0 ** decimals + 0.5)
    digits = str(q).rjust(decimals + 1, "0")
    s = ("-" if x < 0 and q > 0 else "")
    return s + (digits[:-decimals] + "." + digits[-decimals:] if decimals else digits)


def volts_at(k):
    """Saturating at both ends, crossing hover (as tests/run/test_controllers.c)."""
    if k < 200:
        return 0.0
    if k < 1200:
        return 2.5 + 1.5e-3 * (k - 200)
    if k < 1400:
        return 12.0
    return 3.2 + 0.3 * math.sin(0.37 * k) - 0.2 * math.cos(1.3 * k)


class TestBindings(unittest.TestCase):
    def test_reset_and_step(self):
        sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 30, "initial.y": 0.1})
        self.assertEqual(sim.dt, 0.001)
        obs = sim.reset()
        self.assertEqual((obs.t, obs.y, obs.v), (0.0, 0.1, 0.0))
        # hover: omega* = sqrt(g m / C) (the scene starts there)
        self.assertAlmostEqual(obs.omega, 487.96187977802617, places=9)
        obs = sim.step(3.2)
        self.assertEqual(obs.t, 0.001)
        self.assertEqual(obs.v, 3.2)
        for _ in range(999):
            obs = sim.step(0.0)
        # 1 s with the motor off: the fan spins down and the sphere falls to the grille
        self.assertLess(obs.omega, 300.0)
        self.assertEqual(obs.contacts & 1, 1)
        self.assertAlmostEqual(obs.y, 0.0, places=6)
        again = sim.reset()
        self.assertEqual((again.t, again.y), (0.0, 0.1))
        self.assertEqual(sim.step(3.2).y, levitator.Simulation(
            "scenes/hover.yaml", set={"duration": 30, "initial.y": 0.1}).step(3.2).y)

    def test_equals_cli_csv(self):
        n = 2000
        with tempfile.TemporaryDirectory() as d:
            vin = os.path.join(d, "v.csv")
            with open(vin, "w") as f:
                f.write("t,v\n")
                for k in range(n):
                    f.write("%r,%r\n" % (k * 0.001, volts_at(k)))
            out = os.path.join(d, "out.csv")
            subprocess.run([LEV, "run", "scenes/hover.yaml", "--quiet", "--csv", out,
                            "--set", "duration=2", "--set", "initial.y=0.1",
                            "--set", "input.type=csv", "--set", "input.file=" + vin,
                            "--set", "input.interp=hold"], check=True)
            with open(out) as f:
                rows = [line.rstrip("\n").split(",") for line in f][1:]
        sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 2, "initial.y": 0.1})
        obs = [sim.reset()] + [sim.step(volts_at(k)) for k in range(n)]
        self.assertEqual(len(rows), n + 1)
        for k, r in enumerate(rows):
            o = obs[k]
            mine = [fmt_fixed(o.t, 7), fmt_fixed(o.i_a, 7), fmt_fixed(o.omega, 4),
                    fmt_fixed(o.y, 9), fmt_fixed(o.vy, 9), str(o.contacts & 1)]
            cli = [r[0], r[2], r[3], r[4], r[5], r[9]]
            self.assertEqual(mine, cli, "row %d" % k)
            if k < n:   # row k's v: the voltage over [k dt, (k+1) dt), applied by step k
                self.assertEqual(fmt_fixed(obs[k + 1].v, 6), r[1], "v of row %d" % k)
        self.assertEqual(max(o.v for o in obs), 9.0)   # 12 V clamped to motor.v_max

    def test_summary_equals_cli(self):
        # summary() of the session == `run --summary` of the same voltages
        # (input.type csv, hold), every number but the wall time
        n = 3000
        volts = [volts_at(k) for k in range(n)]
        with tempfile.TemporaryDirectory() as d:
            vin = os.path.join(d, "v.csv")
            with open(vin, "w") as f:
                f.write("t,v\n" + "".join("%r,%r\n" % (k * 0.001, v) for k, v in enumerate(volts)))
            sj = os.path.join(d, "s.json")
            subprocess.run([LEV, "run", "scenes/hover.yaml", "--quiet", "--summary", sj,
                            "--set", "duration=3", "--set", "initial.y=0.1",
                            "--set", "input.type=csv", "--set", "input.file=" + vin,
                            "--set", "input.interp=hold"], check=True)
            with open(sj) as f:
                cli = json.load(f)
        sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 3, "initial.y": 0.1})
        sim.reset()
        for v in volts:
            sim.step(v)
        mine = sim.summary()
        for key in ("ok", "verdict", "exit", "steps", "simulated_time", "y", "contact",
                    "saturated", "trace"):
            self.assertEqual(mine[key], cli[key], key)
        self.assertGreater(mine["saturated"]["voltage"]["count"], 0)   # 12 V and 0 V reached
        self.assertGreater(mine["contact"]["grille"]["count"], 0)
        self.assertIsNone(mine["control"])

    def test_scene_error_message(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.yaml")
            with open(bad, "w") as f:
                f.write("duration: 1\ndt: 5\n")
            with self.assertRaises(levitator.SceneError) as cm:
                levitator.Simulation(bad)
            self.assertEqual(str(cm.exception), bad + ":2: dt: must be in [1e-05, 0.01] (got 5)")
        with self.assertRaises(levitator.SceneError) as cm:
            levitator.Simulation("scenes/hover.yaml", set={"sphere.mass": -1})
        self.assertIn("--set sphere.mass: must be", str(cm.exception))
        with self.assertRaises(ValueError):   # SceneError is a ValueError too
            levitator.Simulation("scenes/hover.yaml", set={"no.such_key": 1})

    def test_step_after_duration(self):
        sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 0.01})
        sim.reset()
        for _ in range(10):
            sim.step(3.2)
        with self.assertRaises(levitator.EndOfRun) as cm:
            sim.step(3.2)
        self.assertIn("step after the end of the run", str(cm.exception))

    def test_speed(self):
        # the bench row asks >= 100 000 steps/s; here only a loose floor (shared machine)
        sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 1000})
        sim.reset()
        step = sim.step
        t0 = time.perf_counter()
        for _ in range(20000):
            step(3.2)
        rate = 20000 / (time.perf_counter() - t0)
        self.assertGreater(rate, 20000, "%.0f steps/s" % rate)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
