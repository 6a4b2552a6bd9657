#!/usr/bin/env python3
"""Check a `levitator fit --json` result against the true values (tests of fit).

usage: fit_check.py FIT.json KEY=TRUE... [--rel 0.02] [--sigmas 3]
         [--abs KEY=TOL]... [--val-truth PERCENT --val-points 1]
Each KEY must come back within --rel of its true value (or --abs KEY=TOL for
one whose true value is 0) and within --sigmas of its reported standard
errors; with --val-truth, the frozen validation fit % of the fitted model must
be within --val-points of the fit % of the true parameters.  Prints one line
per check; exit 1 when one fails.
"""
import json
import sys

args = sys.argv[1:]
res = json.load(open(args.pop(0)))
rel, sig, absl, vt, vp = 0.02, 3.0, {}, None, 1.0
truth = {}
while args:
    a = args.pop(0)
    if a == "--rel":
        rel = float(args.pop(0))
    elif a == "--sigmas":
        sig = float(args.pop(0))
    elif a == "--abs":
        k, v = args.pop(0).split("=")
        absl[k] = float(v)
    elif a == "--val-truth":
        vt = float(args.pop(0))
    elif a == "--val-points":
        vp = float(args.pop(0))
    else:
        k, v = a.split("=")
        truth[k] = float(v)
bad = 0
for k, tv in truth.items():
    p = res["params"][k]
    err = p["value"] - tv
    tol = absl.get(k, rel * abs(tv))
    within_tol = abs(err) <= tol
    within_se = p["stderr"] is not None and abs(err) <= sig * p["stderr"]
    ok = within_tol and within_se
    bad += not ok
    print("%s %s: %.6g (true %.6g, error %.3g = %.2f %%, %.2f stderr; stderr %.3g)" % (
        "ok " if ok else "BAD", k, p["value"], tv, err,
        100 * err / tv if tv else float("nan"), err / p["stderr"] if p["stderr"] else float("inf"),
        p["stderr"] if p["stderr"] is not None else float("nan")))
if vt is not None:
    fr = [v for v in res["fit"]["validation"] if v.get("mode") == "frozen"][0]["fit_percent"]
    ok = abs(fr - vt) <= vp
    bad += not ok
    print("%s validation fit %.3f %% vs %.3f %% with the true values" % ("ok " if ok else "BAD", fr, vt))
sys.exit(1 if bad else 0)
