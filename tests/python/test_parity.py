"""The Python binding on par with the CLI (the same facts and results) and
safe to misuse: use after close, threads, NUL characters; reset with a
seed and an initial state, the scene's facts against the analytic hover and
`levitator analyze --json`, n steps per call, done/reason, the scene's own
input (None) against `run --summary`, save/load/deepcopy/pickle, render,
VecSimulation against separate Simulations.  Run by tests/cli/test_python.sh."""
import copy
import gc
import json
import math
import os
import pickle
import subprocess
import sys
import tempfile
import threading
import unittest

import levitator
from levitator import _lib

LEV = os.environ.get("LEV", "build/levitator")
HOVER = "scenes/hover.yaml"
WALL = "scenes/wall_contact.yaml"   # a seeded lateral disturbance: depends on the seed


def traj(sim, volts, n):
    out = []
    for k in range(n):
        o = sim.step(volts(k))
        out.append((o.t, o.y, o.vy, o.omega, o.i_a, o.v, o.contacts))
    return out


class TestMisuse(unittest.TestCase):
    def test_use_after_close_raises(self):
        sim = levitator.Simulation(HOVER, set={"duration": 1})
        sim.reset()
        blob = sim.save_state()
        sim.close()
        sim.close()   # twice: nothing
        calls = [lambda: sim.step(3.2), lambda: sim.step(3.2, n=5), lambda: sim.reset(),
                 lambda: sim.reset(seed=1), lambda: sim.summary(), lambda: sim.steps_left,
                 lambda: sim.state, lambda: sim.state_array(), lambda: sim.save_state(),
                 lambda: sim.load_state(blob), lambda: sim.render(), lambda: copy.deepcopy(sim),
                 lambda: pickle.dumps(sim)]
        for k, call in enumerate(calls):
            with self.assertRaises(levitator.ClosedError, msg="call %d" % k):
                call()
        self.assertTrue(sim.closed)
        vec = levitator.VecSimulation(HOVER, 3)
        vec.close()
        for call in (lambda: vec.step(3.0), lambda: vec.reset(), lambda: vec.error(0),
                     lambda: vec.render(0)):
            with self.assertRaises(levitator.ClosedError):
                call()

    def test_with_and_collection_free_the_handle(self):
        # `with` closes both kinds; a second close does nothing; an object
        # whose scene was refused (no handle) is collected without a complaint
        with levitator.Simulation(HOVER, set={"duration": 1}) as sim:
            sim.reset()
            sim.step(3.2)
        self.assertTrue(sim.closed)
        sim.close()
        with self.assertRaises(levitator.ClosedError):
            sim.step(3.2)
        with levitator.VecSimulation(HOVER, 2) as vec:
            vec.reset()
            self.assertFalse(vec.closed)
        self.assertTrue(vec.closed)
        vec.close()
        with self.assertRaises(levitator.ClosedError):
            vec.step(3.0)
        complaints = []
        old, sys.unraisablehook = sys.unraisablehook, complaints.append
        try:
            for make in (lambda: levitator.Simulation(HOVER, set={"sphere.mass": -1}),
                         lambda: levitator.VecSimulation(HOVER, 2, set={"sphere.mass": -1})):
                with self.assertRaises(levitator.SceneError):
                    make()
            alive = levitator.Simulation(HOVER, set={"duration": 1})
            del alive   # freed on collection, not closed first
            gc.collect()
        finally:
            sys.unraisablehook = old
        self.assertEqual(complaints, [])

    def test_nul_raises_value_error(self):
        with self.assertRaises(ValueError):
            levitator.Simulation(HOVER + "\0junk")
        with self.assertRaises(ValueError):
            levitator.Simulation(HOVER, set={"duration": "2\0junk"})
        with self.assertRaises(ValueError):
            levitator.Simulation(HOVER, set={"dura\0tion": 2})
        with self.assertRaises(ValueError):
            levitator.VecSimulation(HOVER, 2, set={"sphere.mass": "0.002\0"})
        # without the NUL the same override is taken
        self.assertEqual(levitator.Simulation(HOVER, set={"duration": "2"}).duration, 2.0)

    def test_independent_simulations_in_threads(self):
        # 8 threads x 8 simulations, 20 repeats: equal to the sequential runs
        def one(i):
            sim = levitator.Simulation(WALL, set={"duration": 0.2, "seed": 100 + i})
            sim.reset()
            out = traj(sim, lambda k: 3.0 + 0.01 * ((k + i) % 50), 150)
            sim.close()
            return out
        ref = [one(i) for i in range(64)]
        for rep in range(20):
            got = [None] * 64
            errors = []

            def worker(t):
                try:
                    for j in range(8):
                        got[8 * t + j] = one(8 * t + j)
                except Exception as e:   # reported below
                    errors.append(repr(e))
            ths = [threading.Thread(target=worker, args=(t,)) for t in range(8)]
            for th in ths:
                th.start()
            for th in ths:
                th.join(120)
            self.assertFalse(any(th.is_alive() for th in ths), "repeat %d hangs" % rep)
            self.assertEqual(errors, [])
            self.assertEqual(got, ref, "repeat %d" % rep)

    def test_one_simulation_from_threads_is_serialised(self):
        sim = levitator.Simulation(WALL, set={"duration": 100})
        sim.reset()
        errors = []

        def worker():
            try:
                for _ in range(3000):
                    sim.step(3.2)
            except Exception as e:
                errors.append(repr(e))
        ths = [threading.Thread(target=worker) for _ in range(4)]
        for th in ths:
            th.start()
        for th in ths:
            th.join(120)
        self.assertEqual(errors, [])
        ref = levitator.Simulation(WALL, set={"duration": 100})
        ref.reset()
        last = ref.step(3.2, n=12000)
        self.assertEqual(sim.state.t, last.t)
        self.assertEqual(sim.state.y, last.y)   # the same 12000 steps at 3.2 V, in some order

    def test_close_while_another_thread_steps(self):
        sim = levitator.Simulation(HOVER, set={"duration": 1000})
        sim.reset()
        seen = []

        def worker():
            try:
                while True:
                    sim.step(3.2)
            except levitator.ClosedError:
                seen.append("closed")
        th = threading.Thread(target=worker)
        th.start()
        while sim._left > 999000 - 1000:
            pass
        sim.close()
        th.join(30)
        self.assertEqual(seen, ["closed"])


class TestParity(unittest.TestCase):
    def test_reset_seed_and_initial(self):
        sim = levitator.Simulation(WALL, set={"duration": 1})
        sim.reset(seed=5)
        a = traj(sim, lambda k: 3.2, 500)
        sim.reset(seed=5)
        self.assertEqual(traj(sim, lambda k: 3.2, 500), a)
        sim.reset(seed=6)
        self.assertNotEqual(traj(sim, lambda k: 3.2, 500), a)
        # a plain reset is the scene's seed again: as a fresh simulation
        sim.reset()
        fresh = levitator.Simulation(WALL, set={"duration": 1})
        fresh.reset()
        self.assertEqual(traj(sim, lambda k: 3.2, 300), traj(fresh, lambda k: 3.2, 300))
        # initial: height, speed, fan speed; the current that speed's steady state
        o = sim.reset(initial={"height": 0.2, "speed": -0.1, "fan_speed": sim.hover_omega})
        self.assertEqual((o.y, o.vy, o.omega), (0.2, -0.1, sim.hover_omega))
        self.assertAlmostEqual(o.i_a, sim._facts.hover_current, places=12)
        o = sim.reset(initial=(0.3, None, None))
        self.assertEqual(o.y, 0.3)
        self.assertEqual(sim.reset().y, 0.475)   # the scene's own again
        for bad in ({"y": -0.1}, {"y": 2.0}, {"omega": -5}, {"colour": 1}, (1, 2)):
            with self.assertRaises(ValueError):
                sim.reset(initial=bad)

    def test_facts_and_linear_model(self):
        sim = levitator.Simulation(HOVER)
        self.assertEqual((sim.dt, sim.v_max), (0.001, 9.0))
        # the paper's hover: omega* = sqrt(g m / C), v* = R i* + k omega*, i* = b omega* / k
        self.assertAlmostEqual(sim.hover_omega, 487.96187977802617, places=9)
        self.assertAlmostEqual(sim.hover_voltage, 3.207529380855116, places=12)
        self.assertGreater(sim.tube_length, sim.travel)
        self.assertAlmostEqual(sim.travel, sim.tube_length - 2 * sim.sphere_radius, places=12)
        out = subprocess.run([LEV, "analyze", HOVER, "--json"], capture_output=True,
                             check=True, text=True).stdout
        ref = json.loads(out)
        lin = sim.linear_model
        for key in ("A", "B", "C", "D"):
            mine = lin[key]
            theirs = ref[key] if key in ref else ref["model"][key]
            if key in ("C", "D") and not isinstance(theirs[0], list):
                theirs = [theirs]
            self.assertEqual(mine, theirs, key)
        lin["A"][0][0] = 99.0   # a copy: the facts stay
        self.assertNotEqual(sim.linear_model["A"][0][0], 99.0)
        with self.assertRaises(AttributeError):
            sim.v_max = 1.0

    def test_step_n_equals_single_steps(self):
        a = levitator.Simulation(WALL, set={"duration": 1})
        b = levitator.Simulation(WALL, set={"duration": 1})
        a.reset(), b.reset()
        for _ in range(100):
            oa = a.step(3.1)
        ob = b.step(3.1, n=100)
        self.assertEqual(repr(oa), repr(ob))
        self.assertEqual(a.state.as_dict(), b.state.as_dict())

    def test_done_and_reason(self):
        sim = levitator.Simulation(HOVER, set={"duration": 0.05})
        sim.reset()
        o = sim.step(3.2, n=1000)   # stops at the end: no exception
        self.assertEqual((sim.done, sim.reason, sim.steps_left), (True, "end", 0))
        self.assertAlmostEqual(o.t, 0.05, places=12)
        with self.assertRaises(levitator.EndOfRun):
            sim.step(3.2)
        sim.reset()
        self.assertEqual((sim.done, sim.reason), (False, None))
        boom = levitator.Simulation("scenes/default.yaml", set={"fan.thrust_coeff": 1e300})
        boom.reset()
        boom.step(9.0, n=100)
        self.assertEqual((boom.done, boom.reason), (True, "blow-up"))
        self.assertIn("blow-up at t = ", boom.message)
        with self.assertRaises(levitator.SimulationError):
            boom.step(1.0)
        self.assertEqual(boom.summary()["verdict"], "error")
        boom.reset()
        self.assertFalse(boom.done)

    def test_scene_input_equals_cli_summary(self):
        # volts None: the scene's own PID drives; summary() is `run --summary`
        # with the control section (set-points, step metrics)
        for scene in ("scenes/pid_setpoints.yaml", "scenes/lqr_setpoints.yaml"):
            with tempfile.TemporaryDirectory() as d:
                sj = os.path.join(d, "s.json")
                subprocess.run([LEV, "run", scene, "--quiet", "--summary", sj,
                                "--set", "duration=6"], check=True)
                with open(sj) as f:
                    cli = json.load(f)
            sim = levitator.Simulation(scene, set={"duration": 6})
            sim.reset()
            while not sim.done:
                sim.step(None, n=777)
            mine = sim.summary()
            self.assertIsNotNone(mine["control"])
            for key in cli:
                if key != "wall_time":
                    self.assertEqual(mine[key], cli[key], "%s: %s" % (scene, key))

    def test_state(self):
        sim = levitator.Simulation("scenes/pid_setpoints.yaml")
        o = sim.reset()
        st = sim.state
        self.assertEqual((st.t, st.y, st.vy, st.omega, st.v), (o.t, o.y, o.vy, o.omega, o.v))
        self.assertEqual(st.setpoint, 0.2)   # the schedule's first set-point
        for _ in range(50):
            o = sim.step(3.3, n=10)
        st = sim.state
        self.assertEqual(st.y, o.y)
        # the sensor: 1 mm noise (the scene's sensor.noise_std), so near but not equal
        self.assertNotEqual(st.y_meas, st.y)
        self.assertLess(abs(st.y_meas - st.y), 0.01)
        self.assertEqual(len(st.spin), 3)
        self.assertEqual(sim.state_array()[levitator.STATE_FIELDS.index("y")], o.y)
        self.assertIsInstance(st.sat_voltage, bool)

    def test_save_load_copy_pickle(self):
        sim = levitator.Simulation(WALL, set={"duration": 5})
        sim.reset(seed=9)
        sim.step(3.2, n=1500)
        blob = sim.save_state()
        twin = copy.deepcopy(sim)
        pick = pickle.loads(pickle.dumps(sim))
        ref = traj(sim, lambda k: 3.0 + 0.3 * math.sin(0.01 * k), 800)
        self.assertEqual(traj(twin, lambda k: 3.0 + 0.3 * math.sin(0.01 * k), 800), ref)
        self.assertEqual(traj(pick, lambda k: 3.0 + 0.3 * math.sin(0.01 * k), 800), ref)
        sim.load_state(blob)
        self.assertEqual(traj(sim, lambda k: 3.0 + 0.3 * math.sin(0.01 * k), 800), ref)
        other = levitator.Simulation(HOVER)
        with self.assertRaises(levitator.SimulationError):
            other.load_state(blob)   # another scene (another dt? no: another sensor/model)
        with self.assertRaises(levitator.SimulationError):
            sim.load_state(b"garbage")

    def test_render(self):
        sim = levitator.Simulation(HOVER, set={"render.width": 160, "render.height": 120})
        sim.reset()
        img = sim.render()
        fr = sim.render(format="bytes")
        self.assertEqual((fr.width, fr.height, len(fr.data)), (160, 120, 160 * 120 * 3))
        if _lib.np is not None:
            self.assertEqual(img.shape, (120, 160, 3))
            self.assertEqual(img.dtype.name, "uint8")
            self.assertEqual(img.tobytes(), fr.data)
            self.assertGreater(int(img.max()) - int(img.min()), 100)   # not blank

    def test_vec_equals_separate_simulations(self):
        n = 5
        vec = levitator.VecSimulation(WALL, n, set={"duration": 0.3}, seed=42)
        rows = vec.reset()
        volts = [3.0 + 0.1 * i for i in range(n)]
        for _ in range(20):
            rows, status = vec.step(volts, 10)
        lib = _lib.load()
        for i in range(n):
            sim = levitator.Simulation(WALL, set={"duration": 0.3})
            # episode 1: the constructor's reset was episode 0, vec.reset() episode 1
            sim.reset(seed=lib.lev_vec_seed(42, i, 1))
            sim.step(volts[i], n=200)
            mine = [rows[i][k] for k in range(levitator.STATE_DIM)] if _lib.np is not None \
                else list(rows[i * levitator.STATE_DIM:(i + 1) * levitator.STATE_DIM])
            self.assertEqual(repr(mine), repr(list(sim.state_array())), "simulation %d" % i)
        ys = {vec.column(rows, "x")[i] for i in range(n)}
        self.assertEqual(len(ys), n)   # different seeds: different pushes

    def test_vec_autoreset_and_mask(self):
        vec = levitator.VecSimulation(HOVER, 3, set={"duration": 0.01}, seed=1, autoreset=True)
        vec.reset()
        rows, st = vec.step([3.2, 3.2, 3.2], 10)
        self.assertEqual(list(st), [1, 1, 1])   # ENDED
        rows, st = vec.step([3.2, 3.2, 3.2], 4)
        self.assertEqual(list(st), [3, 3, 3])   # RESET: not stepped
        self.assertEqual(list(vec.column(rows, "t")), [0.0, 0.0, 0.0])
        rows, st = vec.step(3.2, 4, reset_mask=[False, True, False])
        self.assertEqual(list(st), [0, 3, 0])
        self.assertEqual([round(t, 9) for t in vec.column(rows, "t")], [0.004, 0.0, 0.004])
        with self.assertRaises(ValueError):
            vec.step([1.0, 2.0])   # 2 values for 3

    def test_vec_from_threads_is_serialised(self):
        vec = levitator.VecSimulation(HOVER, 8, set={"duration": 100})
        vec.reset()
        errors = []

        def worker():
            try:
                for _ in range(200):
                    vec.step(3.2, 5)
            except Exception as e:
                errors.append(repr(e))
        ths = [threading.Thread(target=worker) for _ in range(4)]
        for th in ths:
            th.start()
        for th in ths:
            th.join(120)
        self.assertEqual(errors, [])
        rows, _ = vec.step(3.2, 0)
        self.assertEqual([round(t, 9) for t in vec.column(rows, "t")], [4.0] * 8)

    def test_without_numpy(self):
        # the array module stands in for numpy: the same numbers
        code = ("import sys; sys.modules['numpy'] = None\n"
                "import levitator\n"
                "v = levitator.VecSimulation('%s', 2, set={'duration': 0.1}, seed=3)\n"
                "rows, st = v.step([3.1, 3.3], 50)\n"
                "print(type(rows).__name__, repr(list(rows)), list(st))\n"
                "f = levitator.Simulation('%s', set={'render.width': 64, 'render.height': 48}).render()\n"
                "print(type(f).__name__, f.width, f.height, len(f.data))\n" % (HOVER, HOVER))
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=dict(os.environ), timeout=120)
        self.assertEqual(out.returncode, 0, out.stderr)
        line1, line2 = out.stdout.splitlines()
        self.assertTrue(line1.startswith("array "))
        self.assertEqual(line2, "Frame 64 48 9216")
        v = levitator.VecSimulation(HOVER, 2, set={"duration": 0.1}, seed=3)
        rows, st = v.step([3.1, 3.3], 50)
        flat = [float(x) for x in (rows.ravel() if _lib.np is not None else rows)]
        self.assertEqual(line1.split(" ", 1)[1], "%r %r" % (flat, [0, 0]))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
