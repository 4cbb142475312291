#!/usr/bin/env python3
"""Strip footing (cases/fe_footing): footing pressure q/c versus settlement with the
Prandtl bearing capacity (2 + pi) c. Usage: plot_fe_footing.py run.h5 [--out DIR]"""
from fe_plot_common import case_json, parse_args, save
import h5py, numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    a = parse_args(__doc__)
    with h5py.File(a.h5, "r") as f:
        c = case_json(f)
        uy = f["/series/footing_uy"][...]
        fy = f["/series/footing_fy"][...]
    coh = c["materials"][0]["cohesion"]
    box = [s for s in c["mesh"]["sets"] if s["name"] == "footing"][0]["box"]
    b = box[2] - box[0]  # half-width of the footing (half model)
    q = -fy / b
    qu = (2 + np.pi) * coh
    print(f"final q/c = {q[-1] / coh:.4f}, Prandtl (2 + pi) = {2 + np.pi:.4f}, ratio {q[-1] / qu:.4f}")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(-uy * 1e3, q / coh, "o-", ms=3, label="FE, Q8 reduced, Tresca")
    ax.axhline(2 + np.pi, color="k", ls="--", label=r"Prandtl $(2+\pi)c$")
    ax.set_xlabel("settlement [mm]")
    ax.set_ylabel("footing pressure q / c")
    ax.set_title("Strip footing on Tresca soil")
    ax.legend(loc="lower right")
    fig.tight_layout()
    print("wrote", save(fig, a.out, "footing_load_settlement.png"))


if __name__ == "__main__":
    main()
