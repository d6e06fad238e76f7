#!/usr/bin/python3
"""Plot the resident memory of a soak run (deployment_bench --soak writes <work-dir>/soak-rss.csv: one row per
5-s sample and kind of process, RSS summed over the processes of that kind) to a PNG: one panel per kind, so
that growth shows on its own scale.

    deployment_bench --soak --work-dir DIR
    tests/bench/plot_soak_rss.py DIR/soak-rss.csv [out.png]     (default: soak-rss.png next to the CSV)

Needs Debian's /usr/bin/python3 with python3-matplotlib (Agg backend, no display).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    series = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t, mb = series.setdefault(row["process"], ([], []))
            t.append(float(row["wall_s"]) / 60)
            mb.append(float(row["rss_mb"]))
    return series


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else os.path.splitext(src)[0] + ".png"
    series = read(src)
    if not series:
        sys.exit(f"{src}: no samples")
    fig, axes = plt.subplots(len(series), 1, figsize=(10, 2.2 * len(series)), sharex=True, squeeze=False)
    for ax, (name, (t, mb)) in zip(axes[:, 0], sorted(series.items())):
        ax.plot(t, mb, color="tab:blue")
        ax.set_ylabel("RSS, MB")
        ax.set_title(f"{name} (all processes of this kind)", fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("wall time, min")
    fig.suptitle("deployment_bench --soak: resident memory")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
