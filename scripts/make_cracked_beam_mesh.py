"""Writes cases/cracked_beam/beam.msh: the Q4 mesh of the cracked-beam case (Gmsh 4.1 ASCII).

    /usr/bin/python3 scripts/make_cracked_beam_mesh.py [--case cases/cracked_beam/case.json]

A simply supported beam of span L and depth D (supports at the bottom corners) with a
rectangular hole at the bottom of mid-span that the hexagonal disk block of the case
(particles.hexagonal: radius r, columns, rows) fills exactly: width 2 r + (columns - 1)
sqrt(3) r, height 2 r rows. The grid lines are uniform (about h_target apart) left of,
inside and right of the hole, below and above its top, so the hole edges are mesh lines;
with an even number of elements across the hole there is a node at mid-span.
"""
import argparse
import json
import math
import os
import re

L, D, H_TARGET = 0.5, 0.1, 2.5e-3


def divisions(a, b, even=False):
    n = max(1, round((b - a) / H_TARGET))
    if even and n % 2:
        n += 1
    return [a + (b - a) * k / n for k in range(n + 1)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--case", default=os.path.join(here, "..", "cases", "cracked_beam", "case.json"))
    a = ap.parse_args()
    case = json.loads(re.sub(r"//[^\n]*", "", open(a.case).read()))
    hx = case["particles"]["hexagonal"]
    r, nc, nr = hx["radius"], hx["columns"], hx["rows"]
    w, h = 2 * r + (nc - 1) * math.sqrt(3) * r, 2 * r * nr
    x0, x1 = L / 2 - w / 2, L / 2 + w / 2
    assert abs(hx["origin"][0] - x0) < 1e-12 and abs(hx["origin"][1]) < 1e-12, \
        "particles.hexagonal.origin must be [%.17g, 0]" % x0
    xs = divisions(0, x0)[:-1] + divisions(x0, x1, even=True)[:-1] + divisions(x1, L)
    ys = divisions(0, h)[:-1] + divisions(h, D)
    nx, ny = len(xs), len(ys)
    tag = lambda i, j: 1 + i + j * nx  # noqa: E731
    elems = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            xc, yc = 0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])
            if x0 < xc < x1 and yc < h:
                continue  # the hole the disks fill
            elems.append((tag(i, j), tag(i + 1, j), tag(i + 1, j + 1), tag(i, j + 1)))
    out = os.path.join(os.path.dirname(os.path.abspath(a.case)), "beam.msh")
    with open(out, "w") as f:
        f.write("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n")
        n = nx * ny
        f.write("$Nodes\n1 %d 1 %d\n2 1 0 %d\n" % (n, n, n))
        f.write("".join("%d\n" % (k + 1) for k in range(n)))
        f.write("".join("%.17g %.17g 0\n" % (xs[i], ys[j]) for j in range(ny) for i in range(nx)))
        f.write("$EndNodes\n$Elements\n1 %d 1 %d\n2 1 3 %d\n" % (len(elems), len(elems), len(elems)))
        f.write("".join("%d %d %d %d %d\n" % ((k + 1,) + e) for k, e in enumerate(elems)))
        f.write("$EndElements\n")
    print("%s: %d Q4 elements, %d x %d grid lines; hole x in [%.6g, %.6g], y in [0, %.6g]"
          % (out, len(elems), nx, ny, x0, x1, h))


if __name__ == "__main__":
    main()
