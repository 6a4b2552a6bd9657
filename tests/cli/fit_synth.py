#!/usr/bin/env python3
"""A synthetic measured log from a `levitator run --csv` file (tests of `levitator fit`).

With --ycol y_measured the heights are the simulator's own sensor readings
(sensor.noise_std, sensor.quantization, sensor.delay, range), else:
The sensor model: the reading at t_k is the true height at t_k - delay (a late
sensor; a whole number of rows), plus Gaussian noise (std, m, seeded), quantized
to `quant` m; then written in the log's units (y: m|mm|cm, y_sign, y_offset),
the input in V or percent of v_max, CSV or white-space columns, with or without
a header line; and the YAML descriptor beside it.

usage: fit_synth.py RUN.csv OUT_BASE [--noise M] [--quant M] [--delay-rows N]
       [--yunit mm] [--uunit V|percent] [--vmax V] [--sign 1|-1] [--yoff M]
       [--sep ,|space] [--header] [--seed N]
writes OUT_BASE.txt and OUT_BASE.yaml.
"""
import argparse
import csv
import random

ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("out")
ap.add_argument("--noise", type=float, default=0.0)
ap.add_argument("--quant", type=float, default=0.0)
ap.add_argument("--delay-rows", type=int, default=0)
ap.add_argument("--yunit", default="mm")
ap.add_argument("--uunit", default="V")
ap.add_argument("--vmax", type=float, default=9.0)
ap.add_argument("--sign", type=int, default=1)
ap.add_argument("--yoff", type=float, default=0.0)
ap.add_argument("--sep", default=",")
ap.add_argument("--header", action="store_true")
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--ycol", default="y", help="y_measured: the simulator's own sensor model (sensor.*)")
a = ap.parse_args()

rows = list(csv.DictReader(open(a.run)))
t = [float(r["t"]) for r in rows]
y = [float(r[a.ycol]) for r in rows]
v = [float(r["v"]) for r in rows]
period = t[1] - t[0]
rng = random.Random(a.seed)
scale = {"m": 1.0, "mm": 1e-3, "cm": 1e-2}[a.yunit]
sep = " " if a.sep == "space" else ","
with open(a.out + ".txt", "w") as f:
    if a.header:
        f.write(sep.join(["height_" + a.yunit, "power_" + a.uunit]) + "\n")
    for k in range(len(t)):
        yt = y[max(0, k - a.delay_rows)] + rng.gauss(0.0, a.noise)
        if a.quant > 0:
            yt = round(yt / a.quant) * a.quant
        reading = (yt - a.yoff) / a.sign / scale
        u = v[k] if a.uunit == "V" else 100.0 * v[k] / a.vmax
        f.write(sep.join(["%.6f" % reading, "%.6f" % u]) + "\n")
with open(a.out + ".yaml", "w") as f:
    name = a.out.rsplit("/", 1)[-1]
    f.write("file: %s.txt\nperiod: %.6g\ncolumns: [y, u]\n" % (name, period))
    f.write("units: {y: %s, u: %s}\ny_offset: %.9g\ny_sign: %d\n" % (a.yunit, a.uunit, a.yoff, a.sign))
