"""Plots of a surface-coupled FE + DEM run (fdem run with a "coupling" section).

    /usr/bin/python3 scripts/plot_surface.py OUT/run.h5 --out cases/<case>

Always: <prefix>_energy.png, the coupled energy ledger (FE, DEM, interface, dissipated,
supplied, balance error). A run with probes "load" (loaded node set), "mid" (mid-span
node at mid-depth) and "axis_left", "axis_right" (above the supports at mid-depth), the cracked beam,
also gives <prefix>_load_deflection.png (with the uncracked Timoshenko line from the
mesh extent and the first material) and <prefix>_crack.png (broken disk-disk bonds).
"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fe_plot_common import case_json, save  # noqa: E402


def energy_plot(f, out, prefix):
    s = {k: f["/series/" + k][()] for k in f["/series"].keys()}
    t = s["time"]
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    a.plot(t, s["fe_kinetic"] + s["fe_strain"], label="FE kinetic + strain")
    a.plot(t, s["dem_kinetic"], label="DEM kinetic")
    a.plot(t, s["dem_elastic"] + s["interface_elastic"], label="disk-disk + disk-edge springs")
    a.plot(t, s["dissipated"], label="dissipated (FE damping, DEM, interface)")
    a.plot(t, s["work_in"], "k--", label="work in (gravity, supports, loads)")
    a.plot(t, s["stored"] + s["dissipated"] - s["initial"], "k:", label="stored + dissipated - initial")
    a.set_ylabel("energy (J/m)")
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
    # Relative to the energy in play so far (largest stored, dissipated or supplied energy),
    # floored at 1e-3 of its final value so the first rows (energies ~ 1e-20) do not count.
    scale = np.maximum.accumulate(np.maximum.reduce([np.abs(s["work_in"]), s["stored"], s["dissipated"], s["initial"]]))
    scale = np.maximum(scale, 1e-3 * scale[-1])
    rel = s["balance_error"] / scale
    b.plot(t, rel)
    b.set_ylabel("balance error /\nenergy in play")
    b.set_xlabel("time (s)")
    b.grid(alpha=0.3)
    a.set_title("Energy ledger of the coupled run; max |error| = %.2e of the energy in play" % np.max(np.abs(rel)))
    fig.tight_layout()
    return save(fig, out, prefix + "_energy.png")


def beam_stiffness(f):
    """Uncracked simply supported beam, mid-span point load (per unit thickness, b = 1 m):
    delta = P L^3 / (48 E I) + P L / (4 kappa G A), I = D^3 / 12, A = D, kappa = 5/6."""
    c = case_json(f)
    x = f["/mesh/nodes"][()]
    L = x[:, 0].max() - x[:, 0].min()
    D = x[:, 1].max() - x[:, 1].min()
    E, nu = c["materials"][0]["E"], c["materials"][0].get("nu", 0.3)
    G = E / (2 * (1 + nu))
    compliance = L**3 / (48 * E * D**3 / 12) + L / (4 * 5 / 6 * G * D)
    return 1 / compliance, L, D, c


def beam_plots(f, out, prefix):
    s = {k: f["/series/" + k][()] for k in f["/series"].keys()}
    P = -s["load_fy"]
    d = -(s["mid_uy"] - 0.5 * (s["axis_left_uy"] + s["axis_right_uy"]))
    k, L, D, c = beam_stiffness(f)
    fig, a = plt.subplots(figsize=(7, 5))
    a.plot(d * 1e6, P / 1e3, label="fdem (FE + bonded DEM block)")
    dl = np.linspace(0, d.max(), 50)
    a.plot(dl * 1e6, k * dl / 1e3, "k--", label="uncracked beam, Timoshenko: k = %.4g N/m/m" % k)
    a.set_xlabel("mid-span deflection at mid-depth, relative to the supports (um)")
    a.set_ylabel("load P (kN per m thickness)")
    a.set_ylim(bottom=min(0, P.min() / 1e3))
    a.grid(alpha=0.3)
    a.legend()
    a.set_title("Three-point bending, span %.3g m, depth %.3g m" % (L, D))
    fig.tight_layout()
    p1 = save(fig, out, prefix + "_load_deflection.png")

    # Crack path: disk-disk bonds present at the first snapshot, gone at the last.
    last = str(len(f["/particles"]) - 1)
    x0 = f["/particles/0/position"][()]
    xl = f["/particles/" + last + "/position"][()]
    ids = f["/particles/0/id"][()]
    b0 = f["/contacts/0/pairs"][()][f["/contacts/0/bonded"][()] == 1]
    bl = f["/contacts/" + last + "/pairs"][()][f["/contacts/" + last + "/bonded"][()] == 1]
    keep = {(ids[i], ids[j]) for i, j in bl}
    broken = [(i, j) for i, j in b0 if (ids[i], ids[j]) not in keep and (ids[j], ids[i]) not in keep]
    fig, a = plt.subplots(figsize=(8, 5))
    r = f["/particles/0/radius"][()]
    for (xx, yy), rr in zip(x0, r):
        a.add_patch(plt.Circle((xx, yy), rr, fill=False, lw=0.3, color="0.6"))
    for i, j in broken:
        a.plot([x0[i, 0], x0[j, 0]], [x0[i, 1], x0[j, 1]], "r-", lw=1.5)
    nodes = f["/mesh/nodes"][()]
    conn = f["/mesh/connectivity"][()]
    for e in conn:
        q = nodes[list(e) + [e[0]]]
        a.plot(q[:, 0], q[:, 1], "-", lw=0.2, color="0.8")
    lo, hi = x0.min(axis=0) - 3 * r.max(), x0.max(axis=0) + 3 * r.max()
    a.set_xlim(lo[0] - 0.3 * (hi[0] - lo[0]), hi[0] + 0.3 * (hi[0] - lo[0]))
    a.set_ylim(lo[1] - 0.05 * (hi[1] - lo[1]), hi[1] + 0.6 * (hi[1] - lo[1]))
    a.set_aspect("equal")
    a.set_title("Crack path: %d of %d disk-disk bonds broken (red), t = %.4g s"
                % (len(broken), len(b0), f["/particles/" + last].attrs["time"]))
    fig.tight_layout()
    p2 = save(fig, out, prefix + "_crack.png")
    return [p1, p2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("h5")
    ap.add_argument("--out", default=".")
    ap.add_argument("--prefix", default=None, help="file name prefix (default: the case folder name)")
    a = ap.parse_args()
    with h5py.File(a.h5, "r") as f:
        case_file = f["/meta"].attrs["case_file"]
        case_file = case_file.decode() if isinstance(case_file, bytes) else case_file
        prefix = a.prefix or os.path.basename(os.path.dirname(os.path.abspath(case_file)))
        written = [energy_plot(f, a.out, prefix)]
        if "load_fy" in f["/series"] and "mid_uy" in f["/series"]:
            written += beam_plots(f, a.out, prefix)
    for p in written:
        print(p)


if __name__ == "__main__":
    main()
