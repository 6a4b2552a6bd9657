#!/usr/bin/env python3
"""fit % (MATLAB compare's NRMSE fit) of a synthetic log's measured heights
against a noise-free `levitator run --csv` of the true model: the fit with
the true parameters.  usage: fit_percent.py LOG.txt RUN.csv YSCALE YOFF SIGN"""
import csv
import math
import sys

scale, yoff, sign = float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
meas = []
for line in open(sys.argv[1]):
    f = line.replace(",", " ").split()
    try:
        meas.append(yoff + sign * scale * float(f[0]))
    except ValueError:
        continue
sim = [float(r["y"]) for r in csv.DictReader(open(sys.argv[2]))]
n = min(len(meas), len(sim))
m = sum(meas[:n]) / n
e = math.sqrt(sum((meas[k] - sim[k]) ** 2 for k in range(n)))
d = math.sqrt(sum((meas[k] - m) ** 2 for k in range(n)))
print("%.6f" % (100 * (1 - e / d)))
