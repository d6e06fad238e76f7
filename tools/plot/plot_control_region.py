#!/usr/bin/python3
"""Control region of the plate allocation in the meridian plane (u1, u_yz), per unit k = rho V^2 S / m
(docs/formation.md "Several deputies: the chief-reference allocation"):

  - pair mode (both plates chosen, [AERO] Fig. 5 rotated about x): the filled area |u_yz| <= max_out_of_plane;
    the hatched hole below the paper's pair (phi_c = phi_d + pi) is filled by the same-side pair;
  - chief-reference mode (the chief holds a reference plate theta_c): the closed curve that the deputy's plate
    alone reaches, in the meridian plane through the chief's lateral force (u_yz > 0 along it); the 3-D region
    is that curve turned about the line u_yz = -|g(theta_c)|, a surface, not a volume;
  - the cylinder of the ellipsoid method, dashed.

    plot_control_region.py DIR/control_region.csv --out DIR [--u1-max 1.19] [--uyz-max 0.24] [--title T]
                           [--name control_region.png]

The CSV is written by `constellation study ellipsoid --out DIR`: columns curve (pair | reference | comparison),
theta_c_rad, u1, uyz, uyz_min_paper.
"""
import argparse
import csv
import math
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    pair = {"u1": [], "uyz": [], "min": []}
    loops = {}  # (curve, theta_c) -> [u1], [uyz]
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["curve"] == "pair":
                pair["u1"].append(float(r["u1"]))
                pair["uyz"].append(float(r["uyz"]))
                pair["min"].append(float(r["uyz_min_paper"]))
            else:
                key = (r["curve"], float(r["theta_c_rad"]))
                loops.setdefault(key, ([], []))
                loops[key][0].append(float(r["u1"]))
                loops[key][1].append(float(r["uyz"]))
    return {k: np.array(v) for k, v in pair.items()}, {k: (np.array(a), np.array(b)) for k, (a, b) in loops.items()}


def draw_surface(ax, theta_c, xy):
    """The chief-reference region in 3-D: the loop's first half (phi_d = phi_c, lateral |g_d| - |g_c|) turned
    about the axis u_yz = -|g_c| e."""
    x, y = xy
    half = len(x) // 2
    axis_y = float(np.min(y) + np.max(y)) / 2
    x, radius = x[:half], y[:half] - axis_y
    alpha = np.linspace(0, 2 * np.pi, 73)
    X = np.repeat(x[:, None], len(alpha), axis=1)
    E = axis_y + radius[:, None] * np.cos(alpha)[None, :]  # along e (the chief's lateral force)
    P = radius[:, None] * np.sin(alpha)[None, :]  # perpendicular to e
    ax.plot_surface(X, P, E, color="tab:red", alpha=0.35, linewidth=0, rstride=4, cstride=4)
    ax.plot(x, np.zeros_like(x), axis_y + radius, color="tab:red", lw=1.5)
    ax.plot(x, np.zeros_like(x), axis_y - radius, color="tab:red", lw=1.5)
    ax.scatter([0], [0], [0], color="k", marker="+", s=80, depthshade=False)
    ax.set_xlabel("u1 / k")
    ax.set_ylabel("u_yz across e")
    ax.set_title(f"reference θ_c = {math.degrees(theta_c):.1f}°: the realisable Δf/k, a surface through u = 0\n"
                 "(vertical: u_yz along the chief's lateral force e)", fontsize=9)
    r = float(np.max(np.abs(radius)))
    ax.set_ylim(-1.6 * r, 1.6 * r)
    ax.set_zlim(axis_y - 1.6 * r, axis_y + 1.6 * r)
    ax.view_init(elev=18, azim=-55)
    ax.set_box_aspect((1.8, 1, 1.1), zoom=0.9)
    ax.tick_params(labelsize=7)
    for axis in (ax.yaxis, ax.zaxis):
        axis.set_major_locator(matplotlib.ticker.MaxNLocator(4))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--u1-max", type=float, default=1.19)
    ap.add_argument("--uyz-max", type=float, default=0.24)
    ap.add_argument("--title", default="")
    ap.add_argument("--name", default="control_region.png")
    a = ap.parse_args()
    pair, loops = read(a.csv)
    if len(pair["u1"]) == 0:
        raise SystemExit(a.csv + ": no pair-mode rows")
    big_p = float(np.max(np.abs(pair["u1"])))

    fig = plt.figure(figsize=(15, 7.4), constrained_layout=True)
    grid = fig.add_gridspec(1, 2, width_ratios=[2.1, 1.2])
    ax = fig.add_subplot(grid[0, 0])
    u1, top, hole = pair["u1"], pair["uyz"], pair["min"]
    ax.fill_between(u1, -top, top, color="tab:blue", alpha=0.18, lw=0,
                    label="pair mode: realisable (|u_yz| ≤ max_out_of_plane)")
    ax.plot(u1, top, color="tab:blue", lw=1.2)
    ax.plot(u1, -top, color="tab:blue", lw=1.2)
    ax.fill_between(u1, -hole, hole, facecolor="none", edgecolor="tab:blue", hatch="///", lw=0,
                    label="pair mode: hole of the paper's pair, filled by the same-side pair")
    ax.plot(u1, hole, color="tab:blue", lw=0.6, ls=":")
    ax.plot(u1, -hole, color="tab:blue", lw=0.6, ls=":")
    ax.plot([-a.u1_max, a.u1_max, a.u1_max, -a.u1_max, -a.u1_max],
            [-a.uyz_max, -a.uyz_max, a.uyz_max, a.uyz_max, -a.uyz_max], "k--", lw=1,
            label=f"ellipsoid-method cylinder |u1| ≤ {a.u1_max:.3g}, |u_yz| ≤ {a.uyz_max:.3g}")

    colours = iter(["tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:olive", "tab:gray"])
    ordered = sorted(loops.items(), key=lambda kv: (kv[0][0] != "reference", kv[0][1]))
    y_bar = -1.12 * max(a.uyz_max, float(np.max(top)))
    for (curve, theta_c), (x, y) in ordered:
        ref = curve == "reference"
        colour = "tab:red" if ref else next(colours)
        # Along-track range of the deputy against this chief: u1 in [-P - p(theta_c), -p(theta_c)].
        lo, hi = float(np.min(x)), float(np.max(x))
        half = max(0.0, min(hi, -lo))
        lab = (f"{'reference' if ref else 'chief-reference'} θ_c = {math.degrees(theta_c):.1f}°: "
               f"u1 ∈ [{lo:.3f}, {hi:.3f}], half-width around 0 = {half:.3f}")
        ax.plot(x, y, color=colour, lw=2.4 if ref else 1.1, label=lab, zorder=4 if ref else 3)
        axis_y = float(np.min(y) + np.max(y)) / 2  # = −|g(θ_c)|: the axis the 3-D surface is turned about
        if ref:
            ax.plot([lo, hi], [axis_y, axis_y], color=colour, lw=0.8, ls="-.", zorder=4)
            ax.annotate("axis of the surface (u_yz = −|g(θ_c)|)", (lo, axis_y), xytext=(4, -12),
                        textcoords="offset points", fontsize=8, color=colour)
            ax.plot([lo, hi], [y_bar, y_bar], color=colour, lw=5, solid_capstyle="butt", alpha=0.7)
            ax.annotate("reference: along-track range", (0.5 * (lo + hi), y_bar), xytext=(0, 6),
                        textcoords="offset points", ha="center", fontsize=8, color=colour)
    ax.plot(0, 0, "k+", ms=12, mew=1.5, zorder=5, label="u = 0")
    ax.axhline(0, color="0.6", lw=0.5)
    ax.axvline(0, color="0.6", lw=0.5)
    ax.set_xlim(-1.1 * max(big_p, a.u1_max), 1.1 * max(big_p, a.u1_max))
    ax.set_ylim(1.25 * y_bar, 1.25 * max(a.uyz_max, float(np.max(top))))
    ax.set_xlabel("u1 / k  (along-track, the flow's direction)")
    ax.set_ylabel("u_yz / k  (meridian plane; chief-reference: + along the chief's lateral force)")
    ax.set_title((a.title + "\n" if a.title else "") +
                 "Control region per unit k: pair mode (filled area) and chief-reference mode (closed curves: "
                 "a surface, not a volume)", fontsize=10)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    ax.grid(alpha=0.25)
    reference = [(theta_c, xy) for (curve, theta_c), xy in loops.items() if curve == "reference"]
    if reference:
        draw_surface(fig.add_subplot(grid[0, 1], projection="3d"), *reference[0])
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, a.name)
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main()
