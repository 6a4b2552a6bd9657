#!/usr/bin/python3
"""Write a synthetic sweep folder for the report tests (the layout of docs/design.md, "Interface contract"):

    DIR/sweep.json, DIR/cases/<k>/summary.json (+ run.csv, events.csv for a few)

usage: make_fixture.py DIR N [--samples] [--files K] [--media DIR2] [--seed S]

Cases: a grid over disturbance.force_std x motor.v_max with 3 seeds (or, with
--samples, Monte Carlo samples of sphere.mass); about one in five fails its
expectation "y.max < 0.3", one in thirteen is a runtime error, case N-2 has no
summary (missing).  --files K: K finished cases (0, 7, 14, ...) also get
run.csv and events.csv (default 3); --media DIR2: those also get DIR2's
snapshot.png and video.mp4 (from a real run) when present.  Prints the counts
as JSON on stdout.
"""
import json
import math
import os
import random
import shutil
import sys


def trace_of(k, amp, v_max, n=200, t_end=10.0):
    t = [t_end * i / (n - 1) for i in range(n)]
    sp = [0.15 if ti < 5 else 0.20 for ti in t]
    y, v = [], []
    for ti, s in zip(t, sp):
        t0 = ti if ti < 5 else ti - 5
        base = s * (1 - math.exp(-2.0 * t0)) if ti < 5 else 0.15 + 0.05 * (1 - math.exp(-2.0 * t0))
        yi = base + amp * math.exp(-0.6 * t0) * math.sin(6.0 * t0 + k)
        y.append(round(max(0.0, min(0.42, yi)), 6))
        v.append(round(min(v_max, 5.0 + 20 * (s - yi)), 4))
    return t, y, v, sp


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(obj, f, separators=(",", ":"))
    os.replace(tmp, path)


def write_csv(path, t, y, v, sp):
    with open(path, "w") as f:
        f.write("t,v,i_a,omega,y,vy,v_cmd,x,z,grille,wall,cap,setpoint,y_meas,u,"
                "xhat_i_a,xhat_omega,xhat_y,xhat_vy\n")
        # 5x denser than the trace: the report must decimate it
        m = 5 * len(t)
        for i in range(m):
            ti = t[-1] * i / (m - 1)
            j = min(len(t) - 2, int(ti / t[-1] * (len(t) - 1)))
            a = (ti - t[j]) / (t[j + 1] - t[j])
            yi = y[j] + a * (y[j + 1] - y[j])
            vi = v[j] + a * (v[j + 1] - v[j])
            vy = (y[j + 1] - y[j]) / (t[j + 1] - t[j])
            om = 300 + 40 * vi
            f.write("%.4f,%.4f,%.4f,%.3f,%.6f,%.5f,%.4f,0,0,%d,0,0,%.3f,%.6f,%.4f,nan,nan,nan,nan\n"
                    % (ti, vi, 0.1 * vi, om, yi, vy, vi, 1 if yi < 0.001 else 0, sp[j], yi, vi))


def write_events(path, k):
    with open(path, "w") as f:
        f.write("start,end,kind,impact_speed,peak_penetration\n")
        f.write("0.0000000,0.4100000,grille,0.000000,0.000012000\n")
        f.write("%.7f,%.7f,wall,0.031000,0.000004000\n" % (1.2 + 0.1 * k, 1.25 + 0.1 * k))
        f.write("%.7f,%.7f,voltage,,\n" % (0.0, 0.05))


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    out, n = args[0], int(args[1])
    samples = "--samples" in args
    files = int(args[args.index("--files") + 1]) if "--files" in args else 3
    media = args[args.index("--media") + 1] if "--media" in args else None
    rnd = random.Random(int(args[args.index("--seed") + 1]) if "--seed" in args else 1)
    fstd = [0.0, 0.002, 0.004, 0.006]
    vmax = [8.0, 9.0, 10.0, 11.0, 12.0]
    grid = [] if samples else ["disturbance.force_std", "motor.v_max"]
    os.makedirs(os.path.join(out, "cases"), exist_ok=True)
    write_json(os.path.join(out, "sweep.json"), {
        "sweep": "sweeps/fixture.yaml", "scene": "scenes/pid_setpoints.yaml", "version": "0.1.0",
        "grid": grid, "seeds": not samples, "samples": ["sphere.mass"] if samples else [],
        "report": {"metrics": ["y.max", "y.min", "contact.wall.time", "saturated.voltage.time"]},
        "cases": n})
    counts = {"cases": n, "pass": 0, "fail": 0, "error": 0, "missing": 0, "files": []}
    missing = n - 2 if n >= 3 else -1
    for k in range(n):
        d = os.path.join(out, "cases", str(k))
        os.makedirs(d, exist_ok=True)
        if k == missing:
            counts["missing"] += 1
            continue
        if samples:
            params = {"sphere.mass": round(rnd.gauss(0.002, 0.0002), 7)}
            seed = k
            amp = 0.05 + 40 * (params["sphere.mass"] - 0.0018)
            vm = 10.0
        else:
            seed = k % 3
            cell = k // 3
            params = {"disturbance.force_std": fstd[cell % len(fstd)],
                      "motor.v_max": vmax[(cell // len(fstd)) % len(vmax)]}
            amp = 0.03 + 25 * params["disturbance.force_std"] + 0.01 * seed
            vm = params["motor.v_max"]
        error = k % 13 == 5
        t, y, v, sp = trace_of(k, amp, vm)
        ymax, ymin = max(y), min(y)
        wall_t = round(max(0.0, amp - 0.08) * 3, 4)
        sat_t = round(sum(1 for x in v if x >= vm) * (t[1] - t[0]), 4)
        exps = [{"text": "y.max < 0.3", "ok": ymax < 0.3, "value": ymax},
                {"text": "contact.wall.time < 0.05", "ok": wall_t < 0.05, "value": wall_t}]
        ok = all(e["ok"] for e in exps)
        verdict = "error" if error else ("pass" if ok else "fail")
        counts[verdict] += 1
        s = {
            "scene": "scenes/pid_setpoints.yaml", "ok": ok and not error, "verdict": verdict,
            "error": "simulation diverged at t = 3.2 s (sphere left the tube)" if error else None,
            "exit": 1 if error else (0 if ok else 3),
            "steps": 10000, "simulated_time": 10.0, "wall_time": round(0.02 + 0.01 * rnd.random(), 5),
            "y": {"min": ymin, "max": ymax, "final": y[-1], "mean": sum(y) / len(y)},
            "contact": {"grille": {"time": 0.41, "count": 1, "peak_penetration": 1.2e-5},
                        "wall": {"time": wall_t, "count": 1 if wall_t else 0, "peak_penetration": 4e-6},
                        "cap": {"time": 0.0, "count": 0, "peak_penetration": None}},
            "saturated": {"voltage": {"time": sat_t, "count": 1 if sat_t else 0},
                          "current": {"time": 0.0, "count": 0}},
            "control": [
                {"t0": 0.0, "setpoint": 0.15, "rise_time": 1.1, "overshoot": round(amp / 0.15, 4),
                 "settling_time": 2.4 + amp * 10, "steady_state_error": 0.0004, "error_max": 0.15},
                {"t0": 5.0, "setpoint": 0.20, "rise_time": 1.0, "overshoot": round(amp / 0.2, 4),
                 "settling_time": 2.1 + amp * 10, "steady_state_error": 0.0003, "error_max": 0.05}],
            "expectations": [] if error else exps,
            "trace": {"t": t, "y": y, "v": v, "setpoint": sp},
            "case": k, "params": params, "seed": seed, "outputs": {},
        }
        if len(counts["files"]) < files and not error and k % 7 == 0:
            write_csv(os.path.join(d, "run.csv"), t, y, v, sp)
            write_events(os.path.join(d, "events.csv"), k)
            s["outputs"] = {"csv": "run.csv", "events": "events.csv"}
            for key, f in (("snapshot", "snapshot.png"), ("video", "video.mp4")):
                if media and os.path.exists(os.path.join(media, f)):
                    shutil.copy(os.path.join(media, f), os.path.join(d, f))
                    s["outputs"][key] = f
            counts["files"].append(k)
        write_json(os.path.join(d, "summary.json"), s)
    json.dump(counts, sys.stdout)
    print()


if __name__ == "__main__":
    main()
