"""R_E table of the bridging_wave benchmark (cases/bridging_wave/README.md).

Writes one case file per variant under OUT/, runs `fdem run` on each (one thread) and prints
markdown tables: for every element size h (1, 2, 4 disk spacings d = 2r) and wavelength
lambda/h (5, 10, 20, 40), R_E of the abrupt interface and of every Arlequin variant
(zone 2h, 4h, 8h; linear and cubic weights; particle and nodal ties).

R_E is measured against an all-FE reference bar (pulse.reference_length): the kinetic energy
of the difference of the two FE velocity fields left of the zone, once the packet has gone
there and back, over the initial kinetic energy. The FE bar is the free lattice strip's
continuum (bridging.match_strip).

Usage: /usr/bin/python3 scripts/bridging_wave_table.py BUILD/cases/fdem OUT [--quick]
  --quick: h = 2 d only, zone 4h, cubic, both ties and abrupt (the README's first table)
"""
import json
import math
import os
import re
import subprocess
import sys

fdem, out = sys.argv[1], sys.argv[2]
quick = "--quick" in sys.argv[3:]
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "..", "cases", "bridging_wave", "case.json")) as f:
    base = json.loads("\n".join(l for l in f if not l.lstrip().startswith("//")))

r = 0.005
d = 2 * r
H = 7 * r  # the FE strip: as high as the 4-row lattice's mass per length asks
zone0 = 1.0
# Long-wave speed of the strip continuum (dem/lattice_strip.hpp, 4 rows): E' = EA / H.
E2d = 2e6 / math.sqrt(3) * 0.810989
rho = 2500 * math.pi / (2 * math.sqrt(3))
c = math.sqrt(E2d / rho)


def case_for(h, lam_h, kind, profile, zone_h):
    """kind: particle | nodal | abrupt."""
    lam = lam_h * h
    sigma = 0.6 * lam
    width = zone_h * h
    centre = zone0 - 4 * sigma - h
    travel = 2 * (zone0 + 0.5 * width - centre)
    t = travel / c
    x0 = centre - 4 * sigma - 0.5 * travel - 2 * h
    x0 = zone0 - h * math.ceil((zone0 - x0) / h)  # a node on x = zone0
    lattice = 0.5 * travel + 4 * sigma + 4 * h
    case = json.loads(json.dumps(base))
    end = zone0 if kind == "abrupt" else zone0 + width
    case["mesh"].update(origin=[x0, 0], lx=end - x0, ly=H, nx=round((end - x0) / h), ny=2)
    case["particles"]["hexagonal"]["columns"] = int(lattice / (math.sqrt(3) * r))
    case["bridging"].update(constraint="particle" if kind == "abrupt" else kind,
                            profile=profile, match_strip=True)
    if kind == "abrupt":  # FE ends at x = zone0, the first column of disks on its edge
        case["particles"]["hexagonal"]["origin"] = [zone0 - r, -0.5 * r]
        case["bridging"]["abrupt"] = True
        case["bridging"]["zones"] = [{"shape": "box", "lo": [zone0 - 0.1 * r, 0],
                                      "hi": [zone0 + 0.1 * r, H], "fe_side": "left"}]
    else:
        case["bridging"]["zones"] = [{"shape": "box", "lo": [zone0, 0],
                                      "hi": [zone0 + width, H], "fe_side": "left"}]
    case["pulse"].update(center=centre, sigma=sigma, wavelength=lam, measure_time=t,
                         measure_from=x0 - 1, reference_length=lattice)
    case["time"]["t_end"] = t * 1.001
    case["output"] = {"every": 1000000, "series_every": 1000000}
    return case


def run(name, case):
    dd = os.path.join(out, name)
    os.makedirs(dd, exist_ok=True)
    with open(os.path.join(dd, "case.json"), "w") as f:
        json.dump(case, f, indent=1)
    res = subprocess.run([fdem, "run", os.path.join(dd, "case.json"), "--out",
                          os.path.join(dd, "out"), "--quiet", "--threads", "1"],
                         capture_output=True, text=True)
    m = re.search(r"R_E = ([0-9.eE+-]+)", res.stderr)
    value = "%.2g" % float(m.group(1)) if m else "failed"
    if "is singular" in res.stderr:  # nodal tie: fewer disks than nodes in the zone
        value = "singular"
    if not m:
        sys.stderr.write(name + ": " + res.stderr[-400:] + "\n")
    sys.stderr.write("%s %s\n" % (name, value))
    return value


sizes = (2,) if quick else (1, 2, 4)
variants = [("cubic", 4, "particle"), ("cubic", 4, "nodal")]
if not quick:
    variants = [(p, z, k) for p in ("cubic", "linear") for z in (2, 4, 8)
                for k in ("particle", "nodal")]
lams = (5, 10, 20, 40)
for hd in sizes:
    h = hd * d
    print("\nh = %d d (%g m):\n" % (hd, h))
    print("| variant | " + " | ".join("λ/h = %d" % l for l in lams) + " |")
    print("|---" * (len(lams) + 1) + "|")
    rows = [("abrupt", "abrupt", "cubic", 4)] + [("%s %dh %s" % v, v[2], v[0], v[1])
                                               for v in variants]
    for label, kind, prof, zh in rows:
        vals = [run("h%d_l%d_%s" % (hd, l, "abrupt" if kind == "abrupt" else
                                    "%s%d_%s" % (prof, zh, kind)),
                    case_for(h, l, kind, prof, zh)) for l in lams]
        print("| %s | " % label + " | ".join(vals) + " |", flush=True)
