#!/usr/bin/python3
"""The best non-saturating LQR weights against the size of the initial-deviation ellipsoid ([AERO] Fig. 15):
r_x and r_yz, and the stability degree they give, for sigma from 50 to 500 m.

    plot_sigma_sweep.py DIR/ellipsoid_sigma_sweep.csv --out DIR [--title TEXT]
"""
import argparse
import csv
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    if not rows:
        print("plot_sigma_sweep: no non-saturating weights in %s" % a.csv)
        return 1
    s = [float(r["sigma_m"]) for r in rows]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.semilogy(s, [float(r["r_x"]) for r in rows], "o-", label="r_x")
    ax1.semilogy(s, [float(r["r_yz"]) for r in rows], "s-", label="r_yz")
    ax1.set_xlabel("sigma_1 = sigma_3 (m)")
    ax1.set_ylabel("best non-saturating weight")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend()
    ax2.plot(s, [-float(r["stability_1_s"]) for r in rows], "o-")
    ax2.set_xlabel("sigma_1 = sigma_3 (m)")
    ax2.set_ylabel("stability degree -max Re(lambda) (1/s)")
    ax2.grid(True, alpha=0.3)
    fig.suptitle((a.title + ": " if a.title else "") + "best weights against the initial deviation ([AERO] Fig. 15)")
    fig.tight_layout()
    path = os.path.join(a.out, "ellipsoid_sigma_sweep.png")
    fig.savefig(path, dpi=110)
    print("wrote " + path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
