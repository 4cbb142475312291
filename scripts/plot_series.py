#!/usr/bin/python3
"""Plots of a DEM run's time series (run with /usr/bin/python3: h5py, numpy, matplotlib).

    /usr/bin/python3 scripts/plot_series.py OUT/run.h5 [--out DIR] [--stage N]

Writes DIR/energy.png (energy bookkeeping and balance error versus time) and, for a
periodic-cell run, DIR/biaxial.png: stress ratio q/p and volumetric strain versus axial
strain during stage N (default: the last stage), with q = sigma_1 - sigma_3 and
p = (sigma_1 + sigma_3)/2, compression positive; axial strain is the compressive log
strain of the cell height since the stage started; volumetric strain is positive in
dilation.
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with h5py.File(path, "r") as f:
        return {k: f["series"][k][:] for k in f["series"]}, f["meta"].attrs.get("case_file", "")


def plot_energy(s, out, title):
    t = s["time"]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    work = s["work_gravity"] + s["work_walls"] + s["work_cell"]
    terms = [("kinetic", s["kinetic"]), ("contact elastic", s["elastic"]),
             ("friction", s["dissipated_friction"]), ("viscous damping", s["dissipated_viscous"]),
             ("local damping", s["dissipated_local_damping"]), ("rolling", s["dissipated_rolling"]),
             ("bond breakage", s["dissipated_bonds"])]
    for name, v in terms:
        if np.any(v != 0):
            ax[0].plot(t, v, label=name)
    ax[0].plot(t, work, "k--", label="work in (gravity + walls + cell)")
    ax[0].set_xlabel("time (s)")
    ax[0].set_ylabel("energy (J per m of thickness)")
    ax[0].legend(fontsize=8)
    ax[0].set_title(title)
    scale = np.maximum(np.abs(work), s["kinetic"] + s["elastic"]).max()
    ax[1].plot(t, s["energy_balance_error"] / (scale if scale > 0 else 1.0))
    ax[1].set_xlabel("time (s)")
    ax[1].set_ylabel("(E_kin + E_el + D - W - E_0) / max |W|")
    ax[1].set_title("energy balance error")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy.png"), dpi=120)
    plt.close(fig)


def plot_biaxial(s, out, stage, title):
    sel = s["stage"] == stage
    if not np.any(sel):
        return
    i0 = np.argmax(sel)
    i0 = max(i0 - 1, 0)  # include the state the stage starts from
    sel[i0] = True
    ea = -(s["strain_yy"][sel] - s["strain_yy"][i0]) * 100
    ev = (s["volumetric_strain"][sel] - s["volumetric_strain"][i0]) * 100
    fig, ax = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    ax[0].plot(ea, s["q_over_p"][sel])
    ax[0].set_ylabel("q / p")
    ax[0].set_title(title)
    ax[0].grid(alpha=0.3)
    ax[1].plot(ea, ev)
    ax[1].set_xlabel("axial strain (%)")
    ax[1].set_ylabel("volumetric strain (%, dilation > 0)")
    ax[1].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "biaxial.png"), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--out", default=None)
    ap.add_argument("--stage", type=int, default=None)
    a = ap.parse_args()
    out = a.out or os.path.dirname(os.path.abspath(a.run))
    os.makedirs(out, exist_ok=True)
    s, case = load(a.run)
    title = os.path.basename(os.path.dirname(str(case))) or "run"
    plot_energy(s, out, title)
    written = ["energy.png"]
    if "q_over_p" in s:
        stage = a.stage if a.stage is not None else int(s["stage"].max())
        plot_biaxial(s, out, stage, title)
        written.append("biaxial.png")
    print("wrote " + ", ".join(os.path.join(out, w) for w in written))


if __name__ == "__main__":
    main()
