#!/usr/bin/env python3
"""FE² plots (cases/fe2_biaxial, cases/fe2_hollow_cylinder), run with /usr/bin/python3.

  fe2_plots.py biaxial   OUT_DIR [--out DIR] [--ref DIR]   stress ratio and volumetric strain versus
                                                axial strain, FE² against the pure-DEM tests
                                                (incremental with relaxation, and continuous)
  fe2_plots.py chains    OUT_DIR [--out DIR] [--point Q] [--output K]
                                                force chains of an RVE (rve.h5): line width
                                                proportional to the normal force, broken
                                                bonds in red
  fe2_plots.py chains    OUT_DIR --checkpoint FILE [--point Q|band|far] [--initial FILE]
                                                the same for any Gauss point of a checkpoint
                                                (every RVE is in it): Q, or the point of the
                                                largest (band) or smallest (far) strain
                                                invariant; normal forces from the overlaps
                                                (width proportional, so k_n cancels), broken
                                                bonds against the bonds of --initial (default:
                                                the run's earliest checkpoint)
  fe2_plots.py invariant OUT_DIR [--out DIR] [--output K ...] [--zoom MM] [--points] [--vmax V]
                         [--spirals ALPHA] [--unwrap] [--then DIR ...]
                                                map of the second invariant of strain, per
                                                element or (--points) per Gauss point;
                                                --spirals: log spirals from the inner wall
                                                at ALPHA degrees to the hoop direction (the
                                                slip lines around a cavity; Mohr-Coulomb:
                                                45 - phi/2);
                                                --unwrap: drawn over theta and ln r, where
                                                those log spirals are straight lines
  fe2_plots.py inner     OUT_DIR [--out DIR] [--output K ...] [--then DIR ...]
                                                radial displacement of the inner wall
                                                along the circumference
  fe2_plots.py response  OUT_DIR [--out DIR] [--output K ...] [--then DIR ...]
                                                the section's response: boundary pressures
                                                (from the case's tables at the load level t)
                                                against the inner wall's mean radial
                                                displacement (/series/control_value), the
                                                outputs K marked
--then (invariant, inner, response): the folders of runs restarted from OUT_DIR's
checkpoints (each from the one before), appended; outputs K are numbered as those of one
uninterrupted run (a restart's output j is its checkpoint's output + j).
OUT_DIR is the run's output folder (run.h5, rve.h5). Compression is plotted positive
where said (soil convention); the files store tension positive.
"""
import argparse
import json
import os
import re

import h5py
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PolyCollection

from fe_plot_common import save


def biaxial(a):
    with h5py.File(os.path.join(a.dir, "run.h5"), "r") as f:
        s = {k: f["/series/" + k][...] for k in f["/series"].keys()}
    if a.ref:  # the pure-DEM curves of another run of the case (e.g. a slower inertia number)
        with h5py.File(os.path.join(a.ref, "run.h5"), "r") as f:
            s.update({k: f["/series/" + k][...] for k in f["/series"].keys() if k.startswith("dem_")})
    ea = -s["mean_eyy"]  # axial strain, compression positive
    ev = -(s["mean_exx"] + s["mean_eyy"])  # volumetric, contraction positive
    q = s["mean_syy"] / s["mean_sxx"]
    # The references: "inc" the FE² solve's own protocol (increments, each relaxed to
    # equilibrium), "cont" sheared continuously at the inertia number of the case.
    refs = [(p, lab, st) for p, lab, st in
            (("dem_inc_", "pure DEM, same increments + relaxation", "k--"),
             ("dem_", "pure DEM, continuous at I = 1e-3", "k:"))
            if p + "syy" in s]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.5, 7.0), sharex=True)
    ax.plot(ea * 100, q, "b-", lw=2, label=r"FE$^2$ (1 Q8, 4 RVEs)")
    for p, lab, st in refs:
        ax.plot(-s[p + "eyy"] * 100, s[p + "syy"] / s[p + "sxx"], st, label=lab)
    ax.set_ylabel(r"stress ratio $\sigma_1/\sigma_3$")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("biaxial test: FE$^2$ and the RVE alone")
    ax2.plot(ea * 100, ev * 100, "r-", lw=2, label=r"FE$^2$")
    for p, lab, st in refs:
        ax2.plot(-s[p + "eyy"] * 100, -(s[p + "exx"] + s[p + "eyy"]) * 100, st, label=lab)
    ax2.set_xlabel("axial strain [%] (compression positive)")
    ax2.set_ylabel("volumetric strain [%] (contraction positive)")
    ax2.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    print("wrote", save(fig, a.out, "fe2_biaxial.png"))
    k = int(np.argmax(q))
    print(f"FE2 peak ratio {q[k]:.4f} at axial strain {ea[k]*100:.3f}%, reached axial strain {ea[-1]*100:.2f}%")
    for p, lab, _ in refs:
        de = -s[p + "eyy"]
        dq = s[p + "syy"] / s[p + "sxx"]
        dv = -(s[p + "exx"] + s[p + "eyy"])
        rq = np.interp(ea, de, dq)
        err = np.max(np.abs(q[1:k + 1] - rq[1:k + 1]) / rq[1:k + 1]) if k > 0 else float("nan")
        kd = int(np.argmax(dq))
        print(f"{lab}: peak {dq[kd]:.4f} at {de[kd]*100:.3f}% (FE2/DEM peak {q[k]/dq[kd]-1:+.2%}); "
              f"max relative difference up to the FE2 peak {err:.2%}")
        marks = [m for m in (0.001, 0.002, 0.003, 0.005, 0.01, 0.02, 0.03, 0.05, 0.075, 0.1) if m <= ea[-1] + 1e-9]
        print("  axial strain  " + " ".join(f"{m*100:7.1f}%" for m in marks))
        print("  FE2 ratio     " + " ".join(f"{np.interp(m, ea, q):8.3f}" for m in marks))
        print("  DEM ratio     " + " ".join(f"{np.interp(m, de, dq):8.3f}" for m in marks))
        print("  difference    " + " ".join(f"{np.interp(m, ea, q)/np.interp(m, de, dq)-1:+8.1%}" for m in marks))
        print("  FE2 eps_v %   " + " ".join(f"{np.interp(m, ea, ev)*100:8.3f}" for m in marks))
        print("  DEM eps_v %   " + " ".join(f"{np.interp(m, de, dv)*100:8.3f}" for m in marks))


def _invariant(strain):
    # sqrt(J2) of the in-plane strain tensors (xx, yy, xy, zz = 0), plane strain.
    exx, eyy, exy = strain[:, 0], strain[:, 1], strain[:, 2]
    m = (exx + eyy) / 3.0
    return np.sqrt(0.5 * ((exx - m) ** 2 + (eyy - m) ** 2 + m ** 2) + exy ** 2)


def _checkpoint_rve(path, q):
    with h5py.File(path, "r") as f:
        c = f["/checkpoint"]
        po, ho = c["rve/particle_offset"][...], c["rve/history_offset"][...]
        pd = c["rve/particle_data"][po[q]:po[q + 1]]
        pid = c["rve/particle_id"][po[q]:po[q + 1]]
        ids = c["rve/history_ids"][ho[q]:ho[q + 1]]
        bonded = c["rve/history_bonded"][ho[q]:ho[q + 1]].astype(bool)
        h = c["rve/cell"][q].reshape(2, 2)
    return pd, pid, ids, bonded, h


def chains_from_checkpoint(a):
    ck = a.checkpoint
    with h5py.File(ck, "r") as f:
        strain = f["/checkpoint/states/strain"][...]
        ngp = f["/checkpoint/states/slot"].shape[0]
    inv = _invariant(strain)
    q = int(np.argmax(inv)) if a.point == "band" else int(np.argmin(inv)) if a.point == "far" else int(a.point or 0)
    pd, pid, ids, bonded, h = _checkpoint_rve(ck, q)
    initial = a.initial
    if initial is None:
        cks = [n for n in os.listdir(a.dir) if n.startswith("checkpoint_") and n[11:-3].isdigit()]
        initial = os.path.join(a.dir, min(cks, key=lambda n: int(n[11:-3])))
    _, _, ids0, bonded0, _ = _checkpoint_rve(initial, q)
    x, r = pd[:, 0:2], pd[:, 6]
    index = {int(i): k for k, i in enumerate(pid)}
    hinv = np.linalg.inv(h)

    def branch(i, j):
        dx = x[j] - x[i]
        sd = hinv @ dx
        sd -= np.round(sd)
        return h @ sd

    segs, fn = [], []
    for (a_id, b_id) in ids:
        i, j = index[int(a_id)], index[int(b_id)]
        d = branch(i, j)
        overlap = r[i] + r[j] - np.hypot(*d)
        if overlap > 0:
            segs.append([x[i], x[i] + d])
            fn.append(overlap)
    now = {tuple(sorted(map(int, p))) for p, b in zip(ids, bonded) if b}
    gone = [p for p, b in zip(ids0, bonded0) if b and tuple(sorted(map(int, p))) not in now]
    bsegs = []
    for (a_id, b_id) in gone:
        i, j = index[int(a_id)], index[int(b_id)]
        bsegs.append([x[i], x[i] + branch(i, j)])
    fig, ax = plt.subplots(figsize=(6, 6))
    for xi, ri in zip(x, r):
        ax.add_patch(plt.Circle(xi, ri, fc="0.92", ec="0.7", lw=0.3))
    fn = np.array(fn)
    if len(fn):
        ax.add_collection(LineCollection(np.array(segs), linewidths=4.0 * fn / fn.max(), colors="k"))
    if bsegs:
        ax.add_collection(LineCollection(np.array(bsegs), linewidths=1.2, colors="r", linestyles="--"))
    corners = np.array([[0, 0], h[:, 0], h[:, 0] + h[:, 1], h[:, 1], [0, 0]])
    ax.plot(corners[:, 0], corners[:, 1], "b-", lw=0.8)
    ax.set_aspect("equal")
    ax.autoscale_view()
    with h5py.File(os.path.join(a.dir, "run.h5"), "r") as f:
        per_element = ngp // f["/mesh/connectivity"].shape[0]
    e, g = divmod(q, per_element)
    ax.set_title(f"RVE of element {e}, Gauss point {g} ({os.path.basename(ck)}): strain invariant "
                 f"{inv[q]:.3g}\nnormal forces (black, from overlaps), broken bonds (red, {len(bsegs)})", fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    fig.tight_layout()
    tag = a.point if a.point in ("band", "far") else f"gp{q}"
    print("wrote", save(fig, a.out, f"fe2_chains_{tag}.png"), f"(Gauss point {q}, invariant {inv[q]:.3g})")


def chains(a):
    if a.checkpoint:
        return chains_from_checkpoint(a)
    with h5py.File(os.path.join(a.dir, "rve.h5"), "r") as f:
        pts = sorted(f["/rve"].keys(), key=int)
        q = a.point if a.point is not None else pts[0]
        g = f[f"/rve/{q}"]
        ks = sorted(g.keys(), key=int)
        k = a.output[0] if a.output else ks[-1]
        d = g[str(k)]
        x = d["position"][...]
        r = d["radius"][...]
        pairs = d["pairs"][...].reshape(-1, 2)
        fn = d["fn"][...]
        broken = d["broken_pairs"][...].reshape(-1, 2)
        h = d["cell"][...].reshape(2, 2)
        t = d.attrs["time"]
        e, p = g.attrs["element"], g.attrs["point"]
    hinv = np.linalg.inv(h)

    def segs(pp):
        s = []
        for i, j in pp:
            dx = x[j] - x[i]
            sd = hinv @ dx
            sd -= np.round(sd)
            s.append([x[i], x[i] + h @ sd])
        return np.array(s).reshape(-1, 2, 2)

    fig, ax = plt.subplots(figsize=(6, 6))
    for xi, ri in zip(x, r):
        ax.add_patch(plt.Circle(xi, ri, fc="0.92", ec="0.7", lw=0.3))
    comp = fn > 0
    if comp.any():
        w = 4.0 * fn[comp] / fn[comp].max()
        ax.add_collection(LineCollection(segs(pairs[comp]), linewidths=w, colors="k"))
    if len(broken):
        ax.add_collection(LineCollection(segs(broken), linewidths=1.2, colors="r", linestyles="--"))
    corners = np.array([[0, 0], h[:, 0], h[:, 0] + h[:, 1], h[:, 1], [0, 0]])
    ax.plot(corners[:, 0], corners[:, 1], "b-", lw=0.8)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(f"RVE of element {e}, Gauss point {p}, t = {t:.3g}: normal forces (black),\n"
                 f"broken bonds (red, {len(broken)})", fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    fig.tight_layout()
    print("wrote", save(fig, a.out, f"fe2_chains_gp{q}_out{k}.png"))


class _Outputs:
    """The field outputs of a run and of the runs restarted from it (--then), numbered as
    those of one uninterrupted run: a restart's output 0 is its checkpoint's state, the
    output of the run before it at the same time (the same bits), and its output j follows
    that one by j (the restart's outputs replace the earlier run's from there on)."""

    def __init__(self, a):
        self.src = []  # combined output number -> (run.h5 path, output key there)
        times = []
        for d in [a.dir] + (a.then or []):
            path = os.path.join(d, "run.h5")
            with h5py.File(path, "r") as f:
                ks = sorted(f["/fields"].keys(), key=int)
                t = [f[f"/fields/{k}"].attrs["time"] for k in ks]
            start = len(self.src)
            if self.src:
                hits = [i for i, ti in enumerate(times) if ti == t[0]]
                if not hits:
                    raise SystemExit(f"--then {d}: its first output (t = {t[0]}) is no output of the run before it")
                start = hits[-1]
            self.src = self.src[:start] + [(path, k) for k in ks]
            times = times[:start] + t

    def keys(self):
        return [str(k) for k in range(len(self.src))]

    def read(self, k, name):
        path, key = self._at(k)
        with h5py.File(path, "r") as f:
            return f[f"/fields/{key}/{name}"][...]

    def time(self, k):
        path, key = self._at(k)
        with h5py.File(path, "r") as f:
            return f[f"/fields/{key}"].attrs["time"]

    def _at(self, k):
        if not 0 <= int(k) < len(self.src):
            raise SystemExit(f"--output {k}: the run has outputs 0 to {len(self.src) - 1}")
        return self.src[int(k)]


def _mesh(f):
    x = f["/mesh/nodes"][...]
    c = f["/mesh/connectivity"][...]
    order = [0, 4, 1, 5, 2, 6, 3, 7] if c.shape[1] == 8 else list(range(c.shape[1]))
    return x, c[:, order]


def _gauss_point_cells(f):
    # The 2x2 Gauss points of a Q8 (points row by row from (-,-), fem/quadrature.cpp), each
    # drawn on the quarter of its element nearest to it: corner, two mid-side nodes and the
    # element centre (serendipity interpolation at (0, 0): -1/4 corners, 1/2 mid-sides).
    x = f["/mesh/nodes"][...]
    c = f["/mesh/connectivity"][...]
    centre = -0.25 * x[c[:, :4]].sum(axis=1) + 0.5 * x[c[:, 4:8]].sum(axis=1)
    quarter = {0: (0, 4, 7), 1: (1, 5, 4), 2: (3, 7, 6), 3: (2, 6, 5)}  # point: corner, sides
    polys = []
    for e in range(len(c)):
        for g in range(4):
            k, s1, s2 = quarter[g]
            polys.append([x[c[e, k]], x[c[e, s1]], centre[e], x[c[e, s2]]])
    return np.array(polys)


def _unwrap(p, r_int):
    # (x, y) -> (theta, ln(r / r_int)), both in degrees: a conformal map (angles kept), in
    # which the logarithmic spirals r = r_int exp(theta tan(alpha)) are straight lines at
    # the angle alpha to the theta axis (the hoop direction).
    th = np.degrees(np.arctan2(p[..., 1], p[..., 0]))
    return np.stack([th, np.degrees(np.log(np.hypot(p[..., 0], p[..., 1]) / r_int))], axis=-1)


def _draw_log_spirals(ax, r_int, alpha_deg, r_max_mm, unwrapped):
    # Logarithmic spirals from the inner wall, r = r_int exp(+-(theta - theta0) tan(alpha)):
    # curves at the angle alpha to the hoop direction everywhere, the slip lines of a
    # material around a circular cavity under an axisymmetric stress (the hoop stress the
    # major one; Mohr-Coulomb: alpha = 45 - phi/2 degrees). Every 15 degrees, both senses.
    k = np.tan(np.radians(alpha_deg))
    dtheta = np.log(r_max_mm / r_int) / k  # angle swept from the wall to r_max
    for t0 in np.radians(np.arange(-90.0, 180.0 + 1e-9, 15.0)):
        for sense in (1.0, -1.0):
            th = t0 + sense * np.linspace(0.0, dtheta, 200)
            lr = np.abs(th - t0) * k  # ln(r / r_int)
            if unwrapped:
                px, py = np.degrees(th), np.degrees(lr)
            else:
                px, py = r_int * np.exp(lr) * np.cos(th), r_int * np.exp(lr) * np.sin(th)
            ax.plot(px, py, color="w", lw=0.7, ls="--", alpha=0.8)


def invariant(a):
    runs = _Outputs(a)
    ks = runs.keys()
    outs = a.output or [ks[len(ks) // 2], ks[-1]]
    with h5py.File(os.path.join(a.dir, "run.h5"), "r") as f:
        x, c = _mesh(f)
        if a.points:  # one value per Gauss point (a band one point wide shows)
            if c.shape[1] != 8 or f["/fields/0/strain"].shape[1] != 4:
                raise SystemExit("invariant --points: Q8 elements with 2x2 Gauss points only")
            cells = _gauss_point_cells(f)
    if a.points:
        fields = [(runs.time(k), _invariant(runs.read(k, "strain").reshape(-1, 4))) for k in outs]
    else:
        cells = x[c]
        fields = [(runs.time(k), runs.read(k, "cell/strain_invariant")) for k in outs]
    r_int = 1e3 * np.hypot(x[:, 0], x[:, 1]).min()
    r_max = a.zoom or 1e3 * np.hypot(x[:, 0], x[:, 1]).max()
    if (a.unwrap or a.spirals is not None) and r_int <= 0:
        raise SystemExit("invariant --unwrap/--spirals: a mesh around a cavity at the origin (hollow cylinder) only")
    cells = cells * 1e3
    if a.unwrap:  # one panel above the other: each is wide (90 degrees by ln(r_max / r_int))
        cells = _unwrap(cells, r_int)
        fig, axs = plt.subplots(len(fields), 1, figsize=(9, 0.6 + 9 * np.log(r_max / r_int) / (np.pi / 2) * len(fields)),
                                squeeze=False)
        axs = axs.T
    else:
        fig, axs = plt.subplots(1, len(fields), figsize=(4.5 * len(fields), 4.2), squeeze=False)
    vmax = a.vmax or max(v.max() for _, v in fields)
    for ax, (t, v) in zip(axs[0], fields):
        pc = PolyCollection(cells, array=v, cmap="viridis", edgecolors="none")
        pc.set_clim(0, vmax)
        ax.add_collection(pc)
        ax.autoscale_view()
        if a.spirals is not None:
            _draw_log_spirals(ax, r_int, a.spirals, r_max, a.unwrap)
        if a.unwrap:  # theta across, ln(r / r_int) up (in degrees: angles as drawn), r labelled
            ax.set_xlim(0, 90)
            ax.set_ylim(0, np.degrees(np.log(r_max / r_int)))
            rt = [r for r in (7, 8, 9, 10, 12, 14, 17, 20, 25, 30, 35, 43) if r <= r_max + 1e-9]
            ax.set_yticks(np.degrees(np.log(np.array(rt) / r_int)), [str(r) for r in rt])
            ax.set_ylabel("r [mm] (log scale)")
            ax.set_xlabel(r"$\theta$ [deg]")
        else:
            if a.zoom:  # the inner region, where the strain localizes (mm)
                ax.set_xlim(0, a.zoom)
                ax.set_ylim(0, a.zoom)
            elif a.spirals is not None:
                ax.set_xlim(left=0)
                ax.set_ylim(bottom=0)
            ax.set_xlabel("x [mm]")
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.3g}")
        fig.colorbar(pc, ax=ax, shrink=0.8, label=r"$\sqrt{J_2(\varepsilon)}$")
    fig.tight_layout()
    name = "fe2_strain_invariant" + ("_points" if a.points else "") + ("_unwrapped" if a.unwrap else "")
    print("wrote", save(fig, a.out, name + ".png"))


def inner(a):
    runs = _Outputs(a)
    ks = runs.keys()
    outs = a.output or ks[1:][:: max(1, len(ks) // 5)]
    with h5py.File(os.path.join(a.dir, "run.h5"), "r") as f:
        x = f["/mesh/nodes"][...]
        nodes = f["/mesh/node_sets/inner"][...]
    fig, ax = plt.subplots(figsize=(6, 4))
    th = np.degrees(np.arctan2(x[nodes, 1], x[nodes, 0]))
    o = np.argsort(th)
    rn = np.hypot(x[nodes, 0], x[nodes, 1])
    for k in outs:
        u = runs.read(k, "displacement")
        ur = (u[nodes, 0] * x[nodes, 0] + u[nodes, 1] * x[nodes, 1]) / rn
        ax.plot(th[o], ur[o] * 1e6, "o-", ms=3, label=f"output {k}, t = {runs.time(k):.4g}")
    ax.set_xlabel(r"angle $\theta$ [deg]")
    ax.set_ylabel(r"inner-wall radial displacement $u_r$ [$\mu$m]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    print("wrote", save(fig, a.out, "fe2_inner_wall.png"))


def _pressures(case_text, t):
    """{node set: pressure per series row} of the pressure tables of a case file's text at
    the load levels t. Under displacement control (static.control), a load level below
    `from` continues the load linearly with its slope just after `from` (NewtonSolver)."""
    # Case files allow // comments (core::load_json_file); the strings here hold no "//".
    case = json.loads(re.sub(r"//[^\n]*", "", case_text))
    t = np.asarray(t)
    t0 = case.get("static", {}).get("control", {}).get("from")
    below = np.zeros(len(t), bool)
    if t0 is not None:
        below = np.maximum.accumulate(t >= t0 * (1 - 1e-12)) & (t < t0)
    out = {}
    for b in case["boundary"]:
        if b.get("type") != "pressure" or b.get("function") != "table":
            continue
        tt, vv = b["table_t"], b["table_v"]
        p = np.interp(t, tt, vv)
        if below.any():
            h = 1e-6
            slope = (np.interp(t0 + h, tt, vv) - np.interp(t0, tt, vv)) / h
            p[below] = np.interp(t0, tt, vv) + (t[below] - t0) * slope
        out[b["set"]] = p
    return out


def response(a):
    with h5py.File(os.path.join(a.dir, "run.h5"), "r") as f:
        case_text = f["/meta"].attrs["case_text"]
        t = f["/series/time"][...]
        if "control_value" not in f["/series"]:
            raise SystemExit(f"response: {a.dir}/run.h5 has no /series/control_value (a run without static.control)")
        q = f["/series/control_value"][...]
    for d in a.then or []:  # runs restarted from this one's checkpoints: their rows follow
        with h5py.File(os.path.join(d, "run.h5"), "r") as f:
            t2, q2 = f["/series/time"][...], f["/series/control_value"][...]
        keep = np.nonzero(t == t2[0])[0]  # the restart's first row is the checkpoint's
        n = keep[-1] if len(keep) else len(t)
        t, q = np.concatenate([t[:n], t2]), np.concatenate([q[:n], q2])
    runs = _Outputs(a)
    marks = [(int(k), runs.time(k)) for k in a.output or []]
    p = _pressures(case_text if isinstance(case_text, str) else case_text.decode(), t)
    p0 = p["outer"][0]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for name, style in (("outer", "-"), ("inner", "--")):
        if name in p:
            ax.plot(-q * 1e6, p[name] / p0, style, lw=1.2, label=f"p_{name} / sigma0")
    for k, tk in marks:
        i = int(np.argmin(np.abs(t - tk)))  # the series row of the output (t is not monotonic, but distinct)
        ax.plot(-q[i] * 1e6, p["outer"][i] / p0, "o", ms=6, label=f"output {k}, t = {tk:.4g}")
    ax.set_xlabel(r"inner wall: $-\bar u_r$ [$\mu$m]")
    ax.set_ylabel(r"pressure / $\sigma_0$")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    print("wrote", save(fig, a.out, "fe2_response.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["biaxial", "chains", "invariant", "inner", "response"])
    ap.add_argument("dir")
    ap.add_argument("--out", default=".")
    ap.add_argument("--point", default=None)
    ap.add_argument("--zoom", type=float, default=None, help="invariant: show only x, y < ZOOM mm")
    ap.add_argument("--points", action="store_true", help="invariant: per Gauss point (Q8, 2x2), not per element")
    ap.add_argument("--spirals", type=float, default=None, metavar="ALPHA",
                    help="invariant: draw log spirals from the inner wall at ALPHA degrees to the hoop direction")
    ap.add_argument("--unwrap", action="store_true",
                    help="invariant: theta across, ln r up (log spirals are straight lines)")
    ap.add_argument("--vmax", type=float, default=None, help="invariant: top of the colour scale (default: largest value)")
    ap.add_argument("--ref", default=None, help="biaxial: take the dem_* series from this run folder")
    ap.add_argument("--output", nargs="*", default=None)
    ap.add_argument("--then", nargs="*", default=None,
                    help="invariant, inner, response: folders of runs restarted from this one (outputs numbered as one run)")
    ap.add_argument("--checkpoint", default=None, help="chains: take the RVE from this checkpoint")
    ap.add_argument("--initial", default=None, help="chains --checkpoint: bonds of this checkpoint are the initial ones")
    a = ap.parse_args()
    {"biaxial": biaxial, "chains": chains, "invariant": invariant, "inner": inner, "response": response}[a.what](a)


if __name__ == "__main__":
    main()
