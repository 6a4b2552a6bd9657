#!/usr/bin/env python3
"""Checks of a figure's layout on its pixels (margins, panel titles, likeness
to another image: the paper figures fit for print); standard library only.

    figcheck.py margin FILE.png [BAND]     nothing but background in the outermost BAND px
    figcheck.py titles FILE.png            every panel title sits closer to its own frame
                                           than to the tick labels of the panel above
    figcheck.py similar A.png B.png MIN    edge overlap of two same-size images >= MIN

Exit 0 when the check holds, 1 with the reason on stdout otherwise.
"""
import struct
import sys
import zlib


def read_png(path):
    """Decoded 8-bit RGB(A) pixels as rows of (r, g, b) tuples."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    pos, idat, hdr = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            hdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, ctype, _, _, interlace = hdr
    if depth != 8 or ctype not in (2, 6) or interlace:
        raise ValueError(path + ": only 8-bit RGB/RGBA, not interlaced")
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ft == 1:
                line[i] = (line[i] + a) & 255
            elif ft == 2:
                line[i] = (line[i] + b) & 255
            elif ft == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def ink(px, level=235):
    """Not background (the figures' background is white)."""
    return min(px) < level


def margin(path, band):
    w, h, rows = read_png(path)
    bad = []
    for y in range(h):
        for x in range(w):
            if (x < band or x >= w - band or y < band or y >= h - band) and ink(rows[y][x]):
                bad.append((x, y))
    if bad:
        xs = sorted(set(x for x, _ in bad))
        ys = sorted(set(y for _, y in bad))
        print("%s: %d px of ink in the %d px margin band (x %d..%d, y %d..%d)"
              % (path, len(bad), band, xs[0], xs[-1], ys[0], ys[-1]))
        return 1
    return 0


def titles(path):
    """Panels are found as their frames: rows dark from the common left edge
    of the panels over half the width.  A frame's top line pairs with the next bottom line.  For
    each panel but the first, the ink just above its top line is its title;
    the ink just below the previous panel's bottom line is that panel's tick
    labels.  The title must lie nearer its own frame than those labels."""
    w, h, rows = read_png(path)
    dark = [[max(p) < 170 for p in r] for r in rows]
    # the panels' left edge: the column with the most dark pixels (the y axes
    # of stacked panels share it); a frame line runs from it over half the width
    left = max(range(w), key=lambda x: sum(dark[y][x] for y in range(h)))
    lines = []
    for y in range(h):
        if all(dark[y][x] for x in range(left + 1, min(w, left + w // 2))):
            if not lines or y > lines[-1][-1] + 1:
                lines.append([y])
            else:
                lines[-1].append(y)
    frames = [(ls[0], ls[-1]) for ls in lines]
    panels = [(frames[i][0], frames[i + 1][1]) for i in range(0, len(frames) - 1, 2)]
    if len(panels) < 2:
        print("%s: fewer than two panels found (%d frame lines)" % (path, len(frames)))
        return 1

    def ink_row(y, x0, x1):
        return any(ink(rows[y][x]) for x in range(x0, x1))

    # the columns of the frames' width: where the top line of the first panel is dark
    y0 = panels[0][0]
    cols = [x for x in range(w) if dark[y0][x]]
    x0, x1 = left + 2, cols[-1] - 2
    rc = 0
    for i in range(1, len(panels)):
        top, prev_bot = panels[i][0], panels[i - 1][1]
        # rows of ink between the panels, as runs
        runs, y = [], prev_bot + 1
        while y < top:
            if ink_row(y, x0, x1):
                start = y
                while y < top and ink_row(y, x0, x1):
                    y += 1
                runs.append((start, y - 1))
            y += 1
        # the tick marks hang off the frames: drop runs touching a frame
        runs = [r for r in runs if r[0] > prev_bot + 1 or r[1] - r[0] > 12]
        if len(runs) < 2:
            print("%s: panel %d: no gap between the labels above and its title" % (path, i + 1))
            rc = 1
            continue
        labels, title = runs[0], runs[-1]
        to_own = top - title[1]
        to_above = title[0] - labels[1]
        print("%s: panel %d: title %d px above its frame, %d px below the labels above"
              % (path, i + 1, to_own, to_above))
        if not to_own < to_above:
            print("%s: panel %d: the title reads as the x label of the panel above" % (path, i + 1))
            rc = 1
    return rc


def edges(rows, w, h):
    """Pixels where the grey level changes by more than 64 to the right or below."""
    g = [[sum(p) // 3 for p in r] for r in rows]
    e = set()
    for y in range(h - 1):
        for x in range(w - 1):
            if abs(g[y][x] - g[y][x + 1]) > 64 or abs(g[y][x] - g[y + 1][x]) > 64:
                e.add((x, y))
    return e


def similar(a, b, minimum):
    wa, ha, ra = read_png(a)
    wb, hb, rb = read_png(b)
    if (wa, ha) != (wb, hb):
        print("%s %s: sizes differ (%dx%d, %dx%d)" % (a, b, wa, ha, wb, hb))
        return 1
    ea, eb = edges(ra, wa, ha), edges(rb, wb, hb)

    def near(p, s):
        x, y = p
        return any((x + dx, y + dy) in s for dx in (-2, -1, 0, 1, 2) for dy in (-2, -1, 0, 1, 2))

    # the share of each image's edges that has an edge of the other within 2 px
    fa = sum(near(p, eb) for p in ea) / max(1, len(ea))
    fb = sum(near(p, ea) for p in eb) / max(1, len(eb))
    score = min(fa, fb)
    print("%s vs %s: edge overlap %.3f (%d and %d edge px)" % (a, b, score, len(ea), len(eb)))
    return 0 if score >= minimum else 1


def main(argv):
    if len(argv) >= 3 and argv[1] == "margin":
        return margin(argv[2], int(argv[3]) if len(argv) > 3 else 4)
    if len(argv) == 3 and argv[1] == "titles":
        return titles(argv[2])
    if len(argv) == 5 and argv[1] == "similar":
        return similar(argv[2], argv[3], float(argv[4]))
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
