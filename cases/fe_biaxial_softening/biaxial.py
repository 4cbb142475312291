#!/usr/bin/python3
"""Mesh objectivity of the second-gradient model (cases/fe_biaxial_softening/README.md).

  biaxial.py run FDEM OUT [--threads N] [--meshes a,b] [--modes sg,local] [--check]
      runs structured/rotated/unstructured x second gradient (sg) / local, writes
      OUT/<mesh>_<mode>/run.h5, OUT/bands.json and OUT/bands.png; --check: exit 1 unless
      check() passes (the long test)
  biaxial.py measure RUN.h5      the band of one run (one line)
  biaxial.py plot OUT            the figure alone (OUT/bands.png)

The band is measured from the increment of the accumulated plastic strain (cell averages)
between the last two outputs, dk: its orientation is the principal axis of the element
centroids weighted by dk (elements with dk above 20 % of its maximum), its width the
standard deviation s of their distances to that axis (weights dk x area) divided by
0.18076, the value for a (1 + cos) profile (docs/theory.md eq. 3.31).
"""
import json
import os
import re
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
MESHES = ["structured", "rotated", "unstructured"]
MODES = ["sg", "local"]


def case_text(mesh, mode):
    text = open(os.path.join(HERE, mesh + ".json")).read()
    text = text.replace('"file": "', '"file": "' + HERE + "/")
    if mode == "local":
        text, n = re.subn(r',\s*"second_gradient":\s*\{[^}]*\}', "", text)
        assert n == 1, "second_gradient key not found"
    return text


def fields(f):
    keys = sorted(f["fields"], key=lambda k: f["fields"][k].attrs["time"])
    return [f["fields"][k] for k in keys]


def geometry(f):
    nodes = f["mesh/nodes"][()]
    conn = f["mesh/connectivity"][()][:, :4]
    quads = nodes[conn]  # (e, 4, 2)
    x, y = quads[:, :, 0], quads[:, :, 1]
    area = 0.5 * np.abs(np.sum(x * np.roll(y, -1, 1) - np.roll(x, -1, 1) * y, axis=1))
    return quads, quads.mean(axis=1), area


def measure(path):
    with h5py.File(path, "r") as f:
        quads, c, area = geometry(f)
        fs = fields(f)
        k1 = fs[-1]["cell/plastic_strain"][()]
        k0 = fs[-2]["cell/plastic_strain"][()] if len(fs) > 1 else np.zeros_like(k1)
        t = float(fs[-1].attrs["time"])
        status = f["meta"].attrs.get("status", b"")
    status = status.decode() if isinstance(status, bytes) else str(status)
    dk = np.maximum(k1 - k0, 0.0)
    sel = dk > 0.2 * dk.max()
    w = dk[sel] * area[sel]
    p = c[sel]
    m = (w[:, None] * p).sum(0) / w.sum()
    d = p - m
    cov = (w[:, None, None] * d[:, :, None] * d[:, None, :]).sum(0) / w.sum()
    vals, vecs = np.linalg.eigh(cov)
    axis = vecs[:, 1]
    angle = np.degrees(np.arctan2(axis[1], axis[0])) % 180.0
    normal = np.array([-axis[1], axis[0]])
    # the width from all elements near the axis (the profile across the band)
    dist = (c - m) @ normal
    along = (c - m) @ axis
    half = 0.5 * np.sqrt(12 * vals[1])  # half the band length
    near = (np.abs(along) < 0.8 * half) & (np.abs(dist) < 0.5)
    wn = dk[near] * area[near]
    s = np.sqrt((wn * dist[near] ** 2).sum() / wn.sum())
    return {"time": t, "status": status, "angle_deg": float(angle), "width": float(s / 0.18076),
            "centre": [float(m[0]), float(m[1])], "max_dk": float(dk.max()),
            "max_kappa": float(k1.max())}


def check(bands):
    """Second gradient: width and angle agree within 10 % across the meshes; local: not."""
    ok = True
    for mode in MODES:
        runs = [bands[f"{m}_{mode}"] for m in MESHES if f"{m}_{mode}" in bands]
        if len(runs) < 2:
            continue
        for key in ["width", "angle_deg"]:
            v = np.array([r[key] for r in runs])
            spread = (v.max() - v.min()) / v.mean()
            agree = spread <= 0.10
            print(f"{mode:5s} {key:9s}: {', '.join(f'{x:.3f}' for x in v)}  spread {100 * spread:.1f} %"
                  f" -> {'agree' if agree else 'differ'}")
            if mode == "sg" and not agree:
                ok = False
    return ok


def plot(out, bands):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    fig, axes = plt.subplots(2, 3, figsize=(9, 10))
    for i, mode in enumerate(MODES):
        for j, mesh in enumerate(MESHES):
            ax = axes[i, j]
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            name = f"{mesh}_{mode}"
            path = os.path.join(out, name, "run.h5")
            if not os.path.exists(path):
                ax.set_title(name + " (not run)")
                continue
            with h5py.File(path, "r") as f:
                quads, c, area = geometry(f)
                fs = fields(f)
                k1 = fs[-1]["cell/plastic_strain"][()]
                k0 = fs[-2]["cell/plastic_strain"][()]
            dk = np.maximum(k1 - k0, 0)
            pc = PolyCollection(quads, array=dk / dk.max(), cmap="magma_r", edgecolors="0.7",
                                linewidths=0.15)
            ax.add_collection(pc)
            ax.set_xlim(0, 1)
            ax.set_ylim(0, 2)
            b = bands.get(name, {})
            label = "second gradient" if mode == "sg" else "local"
            ax.set_title(f"{mesh}, {label}\nwidth {b.get('width', 0):.3f} m, "
                         f"{b.get('angle_deg', 0):.1f} deg", fontsize=9)
    fig.suptitle("Plastic-strain increment of the last output (normalized)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bands.png"), dpi=110)


def run(argv):
    fdem, out = argv[0], argv[1]
    threads = argv[argv.index("--threads") + 1] if "--threads" in argv else "1"
    meshes = argv[argv.index("--meshes") + 1].split(",") if "--meshes" in argv else MESHES
    modes = argv[argv.index("--modes") + 1].split(",") if "--modes" in argv else MODES
    os.makedirs(out, exist_ok=True)
    bands_path = os.path.join(out, "bands.json")
    bands = json.load(open(bands_path)) if os.path.exists(bands_path) else {}
    for mesh in meshes:
        for mode in modes:
            name = f"{mesh}_{mode}"
            d = os.path.join(out, name)
            os.makedirs(d, exist_ok=True)
            case = os.path.join(d, "case.json")
            open(case, "w").write(case_text(mesh, mode))
            import time
            t0 = time.time()
            r = subprocess.run([fdem, "run", case, "--out", d, "--threads", threads, "--quiet"],
                               capture_output=True, text=True)
            wall = time.time() - t0
            if r.returncode != 0:
                print(f"{name}: fdem exited with {r.returncode}: {r.stderr.strip()[-300:]}")
            b = measure(os.path.join(d, "run.h5"))
            b["wall_s"] = wall
            b["rc"] = r.returncode
            bands[name] = b
            print(f"{name:20s} t={b['time']:.3f} width {b['width']:.3f} m angle {b['angle_deg']:.1f}"
                  f" deg centre ({b['centre'][0]:.2f}, {b['centre'][1]:.2f}) max kappa"
                  f" {b['max_kappa']:.3g} [{wall:.0f} s, rc {r.returncode}]", flush=True)
            json.dump(bands, open(bands_path, "w"), indent=1)
    plot(out, bands)
    ok = check(bands)
    return 0 if ok or "--check" not in argv else 1


if __name__ == "__main__":
    a = sys.argv[1:]
    if a and a[0] == "run":
        sys.exit(run(a[1:]))
    if a and a[0] == "measure":
        print(json.dumps(measure(a[1])))
        sys.exit(0)
    if a and a[0] == "plot":
        plot(a[1], json.load(open(os.path.join(a[1], "bands.json"))))
        sys.exit(0)
    print(__doc__)
    sys.exit(2)
