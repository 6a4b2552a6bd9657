#!/usr/bin/env python3
"""Layer rules on the built objects (docs/design.md, Layers and interfaces):
no cycle among the folders of src/, and none among the files of one folder
(src/cli excepted: its command table and the commands name each other).
An edge A -> B: an undefined symbol of object A is defined by object B
(nm). The render module's forwarders (src/render/load) define the same names
as the real render functions; a reference is credited to the real one.
Usage: check_layers.py BUILD; prints PASS:/FAIL: lines."""
import collections
import glob
import os
import subprocess
import sys

build = sys.argv[1] if len(sys.argv) > 1 else "build"
root = os.path.join(build, "obj")
objs = sorted(o for o in glob.glob(root + "/*/*.o") + glob.glob(root + "/*/*/*.o")
              if "/gen/" not in o)
if not objs:
    print("FAIL: objects to check: none under %s" % root)
    sys.exit(0)


def folder(o):
    return os.path.relpath(os.path.dirname(o), root)


defs = {}
undef = collections.defaultdict(set)
for o in objs:
    out = subprocess.run(["nm", o], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        p = line.split()
        if len(p) == 3 and p[1] in "TDRBCV":
            # the real definition wins over a forwarder of the same name
            if p[2] not in defs or folder(defs[p[2]]) == "render/load":
                defs[p[2]] = o
        elif len(p) == 2 and p[0] == "U":
            undef[o].add(p[1])

files = collections.defaultdict(set)   # same folder: file -> file
layers = collections.defaultdict(set)  # folder -> folder
why = {}
for o, us in undef.items():
    for u in us:
        t = defs.get(u)
        if t is None or t == o:
            continue
        if folder(t) == folder(o):
            files[o].add(t)
        else:
            layers[folder(o)].add(folder(t))
        why.setdefault((o, t), u)
        why.setdefault((folder(o), folder(t)), u)


def cycles(nodes, adj):
    """Strongly connected components of more than one node (Tarjan)."""
    index, low, stack, on, out, n = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = n[0]
        n[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(adj.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in nodes:
        if v not in index:
            visit(v)
    return out


sys.setrecursionlimit(10000)
folders = sorted(set(folder(o) for o in objs))
bad = cycles(folders, layers)
if not bad:
    print("PASS: no cycle among the %d folders of src/" % len(folders))
for comp in bad:
    edges = ["%s -> %s (%s)" % (a, b, why[(a, b)]) for a in comp for b in sorted(layers[a]) if b in comp]
    print("FAIL: the folders %s form a cycle" % ", ".join(comp))
    print("    " + "; ".join(edges))

bad = [c for c in cycles(objs, files) if folder(c[0]) != "cli"]
if not bad:
    print("PASS: no cycle among the files of a folder (%d objects; src/cli excepted)" % len(objs))
for comp in bad:
    names = [os.path.relpath(c, root) for c in comp]
    edges = ["%s -> %s (%s)" % (os.path.basename(a), os.path.basename(b), why[(a, b)])
             for a in comp for b in sorted(files[a]) if b in comp]
    print("FAIL: the files %s form a cycle" % ", ".join(names))
    print("    " + "; ".join(edges[:12]))
