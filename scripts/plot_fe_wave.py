#!/usr/bin/env python3
"""Wave in a bar (cases/fe_wave): probe velocities versus time, arrival time versus x
against t_ramp/2 + x/c with c = sqrt(E/rho). Usage: plot_fe_wave.py run.h5 [--out DIR]"""
from fe_plot_common import case_json, parse_args, save
import h5py, numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    a = parse_args(__doc__)
    with h5py.File(a.h5, "r") as f:
        c = case_json(f)
        time = f["/series/time"][...]
        probes = [p["name"] for p in c["output"]["probes"]]
        v = {p: f[f"/series/{p}_vx"][...] for p in probes}
        kin, strain, ext = f["/series/kinetic"][...], f["/series/strain"][...], f["/series/external_work"][...]
        bal = f["/series/energy_balance"][...]
    E, rho = c["materials"][0]["E"], c["materials"][0]["rho"]
    cc = np.sqrt(E / rho)
    bc = c["boundary"][0]
    v0, tr = bc["value"], bc["t_ramp"]
    xs = np.array([float(p[1:]) for p in probes])
    arr = []
    for p in probes:
        k = np.argmax(v[p] >= 0.5 * v0)
        t0, t1, a0, a1 = time[k - 1], time[k], v[p][k - 1], v[p][k]
        arr.append(t0 + (0.5 * v0 - a0) / (a1 - a0) * (t1 - t0))
    arr = np.array(arr)
    slope = np.polyfit(xs, arr, 1)[0]
    print(f"fitted speed {1 / slope:.2f} m/s, sqrt(E/rho) = {cc:.2f} m/s, ratio {1 / slope / cc:.4f}")
    print(f"energy balance error at the end: {bal[-1]:.3e} J/m of {ext[-1]:.3e} J/m external work")
    fig, ax = plt.subplots(figsize=(6, 4))
    for p, x in zip(probes, xs):
        ax.plot(time * 1e3, v[p], label=f"x = {x:g} m")
        ax.axvline((tr / 2 + x / cc) * 1e3, color="gray", lw=0.5, ls="--")
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("v_x [m/s]")
    ax.set_title("Pulse front; dashed: t_ramp/2 + x/sqrt(E/rho)")
    ax.legend()
    fig.tight_layout()
    save(fig, a.out, "wave_velocity.png")
    fig, ax = plt.subplots(figsize=(5, 4))
    xx = np.linspace(0, xs.max(), 50)
    ax.plot(xx, (tr / 2 + xx / cc) * 1e3, "k-", label=r"$t_r/2 + x/\sqrt{E/\rho}$")
    ax.plot(xs, arr * 1e3, "o", label="FE half-amplitude arrival")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("arrival time [ms]")
    ax.legend()
    fig.tight_layout()
    save(fig, a.out, "wave_arrival.png")
    print("wrote wave_velocity.png, wave_arrival.png in", a.out)


if __name__ == "__main__":
    main()
