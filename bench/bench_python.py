"""make bench rows: the Python binding's speed.  Prints markdown
rows for bench/run.sh: the C loop on one core (lev_session_step_n, one call
for all steps), Simulation.step one step per call, VecSimulation for
n = 1, 16, 256 (one call per step of all n) and HoverVecEnv over it; the
target: n = 256 at >= 70 % of the C loop and beyond 500 000 env-steps/s.
Best of REPS runs (the machine is shared).
Usage: PYTHONPATH=python python3 bench/bench_python.py [REPS]"""
import sys
import time

import levitator

SCENE = "scenes/hover.yaml"
V_HOVER = 3.207529380855116   # V: the sphere floats (no contact), the regime a controller holds
REPS = int(sys.argv[1]) if len(sys.argv) > 1 else 3


def c_loop():
    sim = levitator.Simulation(SCENE, set={"duration": 1000})
    sim.reset()
    t0 = time.perf_counter()
    sim.step(V_HOVER, n=200000)
    return 200000 / (time.perf_counter() - t0)


def single():
    sim = levitator.Simulation(SCENE, set={"duration": 1000})
    sim.reset()
    step = sim.step
    t0 = time.perf_counter()
    for _ in range(200000):
        step(V_HOVER)
    return 200000 / (time.perf_counter() - t0)


def vec(n):
    def run():
        v = levitator.VecSimulation(SCENE, n, set={"duration": 1000})
        v.reset()
        calls = max(20, 200000 // n)
        volts = [V_HOVER] * n
        if levitator._lib.np is not None:
            volts = levitator._lib.np.full(n, V_HOVER)
        step = v.step
        t0 = time.perf_counter()
        for _ in range(calls):
            step(volts)
        rate = calls * n / (time.perf_counter() - t0)
        v.close()
        return rate
    return run


def gym_vec(n):
    def run():
        import numpy as np
        import levitator.gym
        env = levitator.gym.HoverVecEnv(num_envs=n, duration=1000, frame_skip=1)
        env.reset(seed=0)
        a = np.full((n, 1), V_HOVER, np.float32)
        calls = max(20, 100000 // n)
        t0 = time.perf_counter()
        for _ in range(calls):
            env.step(a)
        rate = calls * n / (time.perf_counter() - t0)
        env.close()
        return rate
    return run


def row(name, value, note):
    print("| %-46s | %12.0f | %10s |" % (name, value, note))


def main():
    # interleaved: every row measured once per round, the best round kept,
    # so that the ratios compare runs under the same load
    runs = [("C loop, one core (Simulation.step(n=200000))", c_loop),
            ("Simulation.step, one step a call", single)]
    runs += [("VecSimulation n = %d, one call a step" % n, vec(n)) for n in (1, 16, 256)]
    try:
        import numpy   # noqa: F401  (levitator.gym needs it)
        runs.append(("levitator.gym.HoverVecEnv n = 256, frame_skip 1", gym_vec(256)))
    except ImportError:
        pass
    best = [0.0] * len(runs)
    for _ in range(REPS):
        for k, (_, fn) in enumerate(runs):
            best[k] = max(best[k], fn())
    c = best[0]
    print("| %-46s | %12s | %10s |" % ("Python: hover.yaml at hover, dt 1 ms (best of %d)" % REPS,
                                        "env-steps/s", "vs C loop"))
    for (name, _), r in zip(runs, best):
        note = "%.2fx" % (r / c)
        if "n = 256, one call" in name and not (r >= 0.7 * c and r > 500000):
            note += " MISSED"
        row(name, r, note)
    if len(runs) == 5:
        print("| %-46s | %12s | %10s |" % ("levitator.gym.HoverVecEnv (needs numpy)", "-", "skip"))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
