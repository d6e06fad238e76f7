#!/usr/bin/python3
"""Contour plots of the ellipsoid study ([AERO] Fig. 8): stability degree and the control ellipsoid's peak
|u1/k| and |u_yz/k| over (r_x, r_yz), the non-saturating region and the optimum.

    plot_ellipsoid.py DIR/ellipsoid_grid.csv --out DIR [--u1-max 1.19] [--uyz-max 0.24]
"""
import argparse
import csv
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("grid")
    ap.add_argument("--out", required=True)
    ap.add_argument("--u1-max", type=float, default=1.19)
    ap.add_argument("--uyz-max", type=float, default=0.24)
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.grid)))
    rx = sorted({float(r["r_x"]) for r in rows})
    ryz = sorted({float(r["r_yz"]) for r in rows})
    ix = {v: i for i, v in enumerate(rx)}
    iy = {v: i for i, v in enumerate(ryz)}
    grids = {k: np.full((len(ryz), len(rx)), np.nan) for k in ("stability_1_s", "peak_u1", "peak_uyz", "saturates")}
    for r in rows:
        i, j = iy[float(r["r_yz"])], ix[float(r["r_x"])]
        for k in grids:
            grids[k][i, j] = float(r[k])
    X, Y = np.meshgrid(np.log10(rx), np.log10(ryz))
    ok = grids["saturates"] < 0.5
    best = None
    if ok.any():
        s = np.where(ok, grids["stability_1_s"], np.inf)
        i, j = np.unravel_index(np.argmin(s), s.shape)
        best = (X[i, j], Y[i, j])
    os.makedirs(a.out, exist_ok=True)
    fig, axs = plt.subplots(1, 3, figsize=(16, 5), constrained_layout=True)
    for ax, (key, title, limit) in zip(axs, [("stability_1_s", "stability degree max Re λ(A−BK) (1/s)", None),
                                             ("peak_u1", "peak |u1/k| over the ellipsoid", a.u1_max),
                                             ("peak_uyz", "peak |u_yz/k| over the ellipsoid", a.uyz_max)]):
        z = grids[key] if key == "stability_1_s" else np.log10(grids[key])
        cs = ax.contourf(X, Y, z, levels=20, cmap="viridis")
        fig.colorbar(cs, ax=ax, label=key if key == "stability_1_s" else "log10 " + key)
        if limit is not None:
            ax.contour(X, Y, grids[key], levels=[limit], colors="red", linewidths=2)
        ax.contour(X, Y, ok.astype(float), levels=[0.5], colors="white", linestyles="--")
        if best:
            ax.plot(*best, "r*", ms=14, label="optimum")
        ax.plot(np.log10(4.5e13), np.log10(4e14), "wo", ms=8, mfc="none", label="[AERO] 4.5e13, 4e14")
        ax.set_xlabel("log10 r_x")
        ax.set_ylabel("log10 r_yz")
        ax.set_title(title)
        ax.legend(loc="lower right", fontsize=8)
    fig.suptitle("Ellipsoid method: red = cylinder limit, white dashed = non-saturating region boundary")
    path = os.path.join(a.out, "ellipsoid_contours.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main()
