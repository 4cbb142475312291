#!/usr/bin/env python3
"""Lamé cylinder (cases/fe_lame): sigma_r, sigma_theta at the Gauss points versus r against
the closed form; prints the largest errors. Usage: plot_fe_lame.py run.h5 [--out DIR]"""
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
        gp = f["/mesh/gauss_points"][...].reshape(-1, 2)
        s = f[f"/fields/{last}/stress"][...].reshape(-1, 4)
        x = f["/mesh/nodes"][...]
        u = f[f"/fields/{last}/displacement"][...]
    ra, rb = c["mesh"]["r_inner"], c["mesh"]["r_outer"]
    p = [b for b in c["boundary"] if b["type"] == "pressure"][0]["value"]
    E, nu = c["materials"][0]["E"], c["materials"][0].get("nu", 0.3)
    A = p * ra**2 / (rb**2 - ra**2)
    B = p * ra**2 * rb**2 / (rb**2 - ra**2)
    r = np.hypot(gp[:, 0], gp[:, 1])
    cs, sn = gp[:, 0] / r, gp[:, 1] / r
    srr = cs**2 * s[:, 0] + sn**2 * s[:, 1] + 2 * cs * sn * s[:, 2]
    stt = sn**2 * s[:, 0] + cs**2 * s[:, 1] - 2 * cs * sn * s[:, 2]
    rn = np.hypot(x[:, 0], x[:, 1])
    ur = (u[:, 0] * x[:, 0] + u[:, 1] * x[:, 1]) / rn
    ur_ex = (1 + nu) / E * ((1 - 2 * nu) * A * rn + B / rn)
    print(f"max |sigma_r - exact| / p     = {np.max(np.abs(srr - (A - B / r**2))) / p:.2e}")
    print(f"max |sigma_theta - exact| / p = {np.max(np.abs(stt - (A + B / r**2))) / p:.2e}")
    print(f"max |u_r - exact| / u_r(a)    = {np.max(np.abs(ur - ur_ex)) / ((1 + nu) / E * ((1 - 2 * nu) * A * ra + B / ra)):.2e}")
    rr = np.linspace(ra, rb, 200)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(rr * 1e3, (A - B / rr**2) / 1e3, "k-", label=r"$\sigma_r$ closed form")
    ax.plot(rr * 1e3, (A + B / rr**2) / 1e3, "k--", label=r"$\sigma_\theta$ closed form")
    ax.plot(r * 1e3, srr / 1e3, "o", ms=3, label=r"$\sigma_r$ FE (Gauss points)")
    ax.plot(r * 1e3, stt / 1e3, "s", ms=3, label=r"$\sigma_\theta$ FE (Gauss points)")
    ax.set_xlabel("r [mm]")
    ax.set_ylabel("stress [kPa] (tension positive)")
    ax.set_title("Lamé cylinder, internal pressure %.0f kPa" % (p / 1e3))
    ax.legend()
    fig.tight_layout()
    print("wrote", save(fig, a.out, "lame_stress.png"))


if __name__ == "__main__":
    main()
