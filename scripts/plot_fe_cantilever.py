#!/usr/bin/env python3
"""Cantilever (cases/fe_cantilever): deflection of the axis against Timoshenko's closed form.
Usage: plot_fe_cantilever.py run.h5 [--out DIR]"""
from fe_plot_common import case_json, parse_args, save
import h5py, numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    a = parse_args(__doc__)
    with h5py.File(a.h5, "r") as f:
        c = case_json(f)
        last = str(max(int(k) for k in f["/fields"].keys()))
        x = f["/mesh/nodes"][...]
        u = f[f"/fields/{last}/displacement"][...]
    m = c["mesh"]
    L, D, y0 = m["lx"], m["ly"], m["origin"][1]
    E, nu = c["materials"][0]["E"], c["materials"][0].get("nu", 0.3)
    ty = [b for b in c["boundary"] if b["type"] == "traction"][0]["traction"][1]
    P = -ty * D
    I = D**3 / 12
    axis = np.abs(x[:, 1] - (y0 + D / 2)) < 1e-9
    xs = x[axis, 0]
    order = np.argsort(xs)
    xs, uy = xs[order], u[axis, 1][order]
    xx = np.linspace(0, L, 200)
    exact = lambda z: -P / (6 * E * I) * ((4 + 5 * nu) * D**2 * z / 4 + (3 * L - z) * z**2)
    print(f"tip deflection FE {uy[-1]:.6e} m, closed form {exact(L):.6e} m, ratio {uy[-1] / exact(L):.5f}")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(xx, exact(xx) * 1e3, "k-", label="Timoshenko closed form")
    ax.plot(xs, uy * 1e3, "o", ms=3, label="FE (Q8), clamped end")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("deflection of the axis [mm]")
    ax.set_title("Cantilever, end load P = %.0f kN/m" % (P / 1e3))
    ax.legend()
    fig.tight_layout()
    print("wrote", save(fig, a.out, "cantilever_deflection.png"))


if __name__ == "__main__":
    main()
