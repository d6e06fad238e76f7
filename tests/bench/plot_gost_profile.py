#!/usr/bin/python3
"""Plot the CSV of gost_profile (GOST R 25645.166-2004 density along one 340 km orbit of [AERO] section 3.3,
next to the exponential model and the constant 1e-11 kg/m^3) to a PNG.

    gost_profile > profile.csv
    tests/bench/plot_gost_profile.py profile.csv [out.png]     (default: profile.png next to the CSV)

Needs Debian's /usr/bin/python3 with python3-matplotlib (Agg backend, no display).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = [line for line in f if not line.startswith("#")]
    data = {}
    for row in csv.DictReader(rows):
        for key, value in row.items():
            data.setdefault(key, []).append(float(value))
    return data


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else os.path.splitext(src)[0] + ".png"
    d = read(src)
    t_min = [t / 60 for t in d["t_s"]]
    gost, expo, const = d["rho_gost_kg_m3"], d["rho_exponential_kg_m3"], d["rho_constant_kg_m3"]

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(10, 7), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    ax.plot(t_min, gost, label="GOST R 25645.166-2004 (F10.7 = F81 = 125, Kp = 2)", color="tab:red")
    ax.plot(t_min, expo, label="exponential (Vallado Table 8-4)", color="tab:blue")
    ax.plot(t_min, const, label="constant 1e-11 (controller)", color="black", linestyle="--")
    ax.set_ylabel("density, kg/m³")
    lo, hi = min(gost), max(gost)
    ax.set_title(
        "Density along one orbit: a = 6711 km, i = 51.7°, 2012-01-01T00:00Z\n"
        f"GOST {lo:.3g} .. {hi:.3g} kg/m³ (max/min ×{hi / lo:.2f})"
    )
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=9)

    ax2.plot(t_min, d["phi_deg"], label="φ: angle from the GOST density maximum, deg", color="tab:red")
    ax2.plot(t_min, d["sun_angle_deg"], label="angle to the Sun, deg", color="tab:orange")
    ax2.plot(t_min, d["latitude_deg"], label="geocentric latitude, deg", color="tab:green")
    ax2.set_ylabel("deg")
    ax2.set_xlabel("time since epoch, min")
    ax2.grid(True, alpha=0.3)
    alt = ax2.twinx()
    alt.plot(t_min, [h / 1e3 for h in d["altitude_m"]], color="gray", linestyle=":", label="altitude (WGS-84), km")
    alt.set_ylabel("altitude above WGS-84, km")
    h_km = [h / 1e3 for h in d["altitude_m"]]
    alt.set_ylim(min(h_km) - 1, max(h_km) + 1.3 * (max(h_km) - min(h_km)))  # keep the legend area free
    lines = ax2.get_legend_handles_labels()
    lines_alt = alt.get_legend_handles_labels()
    ax2.set_ylim(-60, 250)
    alt.legend(lines[0] + lines_alt[0], lines[1] + lines_alt[1], loc="upper center", ncol=2, fontsize=8)

    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
