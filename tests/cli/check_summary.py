#!/usr/bin/python3
"""Recompute a run summary from the run's own CSV (every step) and events CSV,
independently of the C code, and compare.  Usage:
    check_summary.py SUMMARY.json RUN.csv EVENTS.csv DT [Y0]
Y0: initial.y (closed loop: the first setpoint step starts there).
Prints one line per mismatch; exits 1 on any."""
import csv, json, math, sys

summ, run_csv, ev_csv, dt = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
y_init = float(sys.argv[5]) if len(sys.argv) > 5 else None
s = json.load(open(summ))
rows = list(csv.DictReader(open(run_csv)))
events = list(csv.DictReader(open(ev_csv)))
bad = []

def close(name, got, want, tol):
    if got is None or want is None:
        if got is not want:
            bad.append(f"{name}: summary {got}, recomputed {want}")
        return
    if not abs(got - want) <= tol:
        bad.append(f"{name}: summary {got!r}, recomputed {want!r} (tol {tol})")

t = [float(r["t"]) for r in rows]
y = [float(r["y"]) for r in rows]
# the CSV writes y with 9 decimals: half a unit of the last digit
YT = 6e-10
close("steps", s["steps"], len(rows) - 1, 0)
close("simulated_time", s["simulated_time"], t[-1], 1e-7)
close("y.min", s["y"]["min"], min(y), YT)
close("y.max", s["y"]["max"], max(y), YT)
close("y.final", s["y"]["final"], y[-1], YT)
close("y.mean", s["y"]["mean"], sum(y) / len(y), YT)

# contacts: a row's flag covers the step that ended at its time (none at t = 0)
for k in ("grille", "wall", "cap"):
    flag = [r[k] == "1" for r in rows]
    time = dt * sum(1 for i in range(1, len(rows)) if flag[i])
    # events: contacts closer than 10 ms (end of one to the start of the next)
    # are one (docs/design.md, "Events CSV")
    count, last_end = 0, None
    for i in range(len(rows)):
        if flag[i] and (i == 0 or not flag[i - 1]):
            if last_end is None or t[i] - last_end >= 0.010 - 1e-9:
                count += 1
        if i > 0 and flag[i - 1] and not flag[i]:
            last_end = t[i]
    close(f"contact.{k}.time", s["contact"][k]["time"], time, 1e-9 * max(1, time))
    close(f"contact.{k}.count", s["contact"][k]["count"], count, 0)
    ev = [e for e in events if e["kind"] == k]
    close(f"contact.{k}.count (events)", s["contact"][k]["count"], len(ev), 0)
    peak = max([float(e["peak_penetration"]) for e in ev], default=0.0)
    close(f"contact.{k}.peak_penetration", s["contact"][k]["peak_penetration"], peak, 6e-10)
    # one definition of an interval (run_events.h): a run of flagged rows
    # i0..i1 covers (t[i0 - 1], t[i1]]; runs closer than 10 ms (from the row
    # after one to the first row of the next) merge; duration = the steps
    # flagged in it.  The events' rows from the flags, and the summary's time
    # from the events' durations.
    want, i = [], 0
    while i < len(rows):
        if not flag[i]:
            i += 1
            continue
        i0 = i
        while i < len(rows) and flag[i]:
            i += 1
        i1 = i - 1
        start = t[i0 - 1] if i0 > 0 else t[0]
        held = dt * sum(1 for j in range(max(i0, 1), i1 + 1))
        after = t[i] if i < len(rows) else None   # the first row without it
        if want and want[-1][3] is not None and t[i0] - want[-1][3] < 0.010 - 1e-9:
            want[-1] = (want[-1][0], t[i1], want[-1][2] + held, after)
        else:
            want.append((start, t[i1], held, after))
    if len(want) != len(ev):
        bad.append(f"{k}: {len(ev)} events, {len(want)} recomputed from the run CSV")
    for (w0, w1, wd, _), e in zip(want, ev):
        if abs(float(e["start"]) - w0) > 1e-7 or abs(float(e["end"]) - w1) > 1e-7 or \
                abs(float(e["duration"]) - wd) > 1e-7 * max(1, len(rows)):
            bad.append(f"{k} event {e['start']}..{e['end']} ({e['duration']} s): "
                       f"recomputed {w0:.7f}..{w1:.7f} ({wd:.7f} s)")
            break
    close(f"contact.{k}.time (sum of event durations)", s["contact"][k]["time"],
          sum(float(e["duration"]) for e in ev), 1e-7 * max(1, len(ev)))

# saturation (not in the run CSV, never merged): an event covers (start, end],
# its duration end - start; the summary's time their sum
for k in ("voltage", "current"):
    ev = [e for e in events if e["kind"] == k]
    time = sum(float(e["end"]) - float(e["start"]) for e in ev)
    for e in ev:
        if abs(float(e["duration"]) - (float(e["end"]) - float(e["start"]))) > 2e-7:
            bad.append(f"{k} event {e['start']}..{e['end']}: duration {e['duration']}")
            break
    close(f"saturated.{k}.time", s["saturated"][k]["time"], time, 1e-7 * max(1, len(ev)))
    close(f"saturated.{k}.count", s["saturated"][k]["count"], len(ev), 0)

# control: per setpoint segment, the step response metrics
if s["control"] is not None:
    sp = [float(r["setpoint"]) for r in rows]
    # segments: where the setpoint column changes (and the first one from initial.y)
    starts = [0] + [i for i in range(1, len(rows)) if sp[i] != sp[i - 1]]
    # the schedule's entries sharing one setpoint value show no change in the CSV:
    # compare the segments the CSV shows with the summary's entries by t0
    segs = {}
    for n, i0 in enumerate(starts):
        i1 = starts[n + 1] if n + 1 < len(starts) else len(rows)
        segs[round(t[i0], 6)] = (i0, i1)
    prev = y_init
    for c in s["control"]:
        y1 = c["setpoint"]
        y0 = prev
        prev = y1
        key = round(c["t0"], 6)
        if key not in segs or y0 is None or y1 == y0:
            continue
        i0, i1 = segs[key]
        tt, yy = t[i0:i1], y[i0:i1]
        span = y1 - y0
        prog = [(v - y0) / span for v in yy]
        def cross(level):
            if prog[0] >= level:
                return tt[0]
            for i in range(1, len(prog)):
                if prog[i] >= level:
                    return tt[i - 1] + (level - prog[i - 1]) / (prog[i] - prog[i - 1]) * (tt[i] - tt[i - 1])
            return None
        t10, t90 = cross(0.1), cross(0.9)
        rise = None if t10 is None or t90 is None else t90 - t10
        peak = max(prog)
        over = 100 * (peak - 1) if peak > 1 else 0.0
        band = 0.02 * abs(span)
        out = [abs(v - y1) > band for v in yy]
        if out[-1]:
            settle, emax = None, None
        elif not any(out):
            settle, emax = tt[0] - c["t0"], max(abs(v - y1) for v in yy)
        else:
            last = max(i for i in range(len(out)) if out[i])
            e0, e1 = abs(yy[last] - y1), abs(yy[last + 1] - y1)
            settle = tt[last] + (e0 - band) / (e0 - e1) * (tt[last + 1] - tt[last]) - c["t0"]
            emax = max(abs(v - y1) for v in yy[last + 1:])
        tail = tt[-1] - 0.1 * (tt[-1] - tt[0])
        tl = [y1 - v for v, ti in zip(yy, tt) if ti >= tail]
        sse = sum(tl) / len(tl)
        name = f"control t0={c['t0']}"
        close(name + " rise_time", c["rise_time"], rise, 1e-5)
        close(name + " overshoot", c["overshoot"], over, 1e-5)
        close(name + " settling_time", c["settling_time"], settle, 1e-4)
        close(name + " steady_state_error", c["steady_state_error"], sse, 1e-8)
        close(name + " error_max", c["error_max"], emax, 1e-8)
        if rise is None and settle is None:
            bad.append(name + ": nothing to compare (the test needs a step that settles)")

compared = sum(1 for c in (s["control"] or []) if c["rise_time"] is not None)
if s["control"] is not None and compared == 0:
    bad.append("control: no segment with a rise time to compare")
for b in bad:
    print(b)
sys.exit(1 if bad else 0)
