#!/usr/bin/env python3
"""[AERO] §3.3 density-mismatch study: run a formation scenario (the full simulation: J2, GOST density, IGRF)
with different constant densities assumed by the chief's LQR controller and compare the LQR functional over a
finite time T (the paper's Fig. 21).

Usage:
  /usr/bin/python3 tools/sweep/density_mismatch_study.py SCENARIO --out DIR [--densities a,b,...] [--jobs N]
      [--duration S] [--domain-base D] [--constellation PATH] [--reference RHO] [--linear SCENARIO]
      [--orbit-period S] [--timeout S] [--stall-timeout S] [--retries N] [--delete-recordings]
      [--analyse-only]

What the paper says ([AERO] = Ivanov & Kushniruk 2017, KIAM preprint 53, §3.3, Figs. 21-22):
  - The LQR feedback (eq. 14, u = -R^-1 B^T P e, P from the Riccati equation 15) minimises the functional
    eq. (13)   J = ∫_0^∞ (e^T Q e + u^T R u) dt,   e = x - x_d (eq. 12), Q = I (6x6), R = diag(r_x, r_yz, r_yz)
    (§3.1: "Q ... пусть для определенности она будет единичной", R = diag(r_x, r_yz, r_yz)).
  - §3.3 takes "as the integral characteristic of the algorithm the functional (13) with a finite time T":
    J = ∫_0^T (e^T Q e + u^T R u) dt (unnumbered, right after Fig. 20), and compares runs by the ratio J / J0,
    where J0 is that functional "for the algorithm working without perturbations and with a constant density"
    ("для работы алгоритма без учета возмущений и с постоянной плотностью"), i.e. the linear case of §3.2
    (central field, true density constant = the assumed 1e-11 kg/m^3; scenarios/formation-linear-340km.yaml).
  - Fig. 21: J/J0 against the assumed constant density; for rho < 9e-12 kg/m^3 the algorithm stops working
    because the control saturates and the trajectory diverges (Fig. 22a, rho = 6e-12); above 1e-11, J/J0 grows
    monotonically and smoothly: the weights r_x = 4.5e13, r_yz = 4e14 no longer give the fastest convergence for
    that density (Fig. 22b, rho = 5e-11) — converging, ever slower.

What this script computes, per case (assumed density rho):
  - DIR/cases/<rho>/scenario.yaml: SCENARIO with only `formation: controller: assumed_density_kg_m3:` replaced
    (a text substitution of that one line; it fails if the key is missing, e.g. when the scenario gives k_m_s2)
    and, with --duration, the top-level `duration_s:`. `constellation run` on it with `--domain D + i`
    (N at a time, recording on), log in DIR/cases/<rho>/run.log; `constellation export recording.mcap --csv
    DIR/cases/<rho>/csv --topics cs/formation_telemetry`.
  - J = sum over the deputies of the trapezoid rule over the controller steps t_k in [0, T] of
    e_k^T e_k + u_k^T R u_k, with e = FormationTelemetry.deviation (m, m/s), u = u_commanded_m_s2 (the LQR's
    u = -K e, the u of eq. 13; J_allocated uses the allocation's u_allocated_m_s2 instead), R from the case's
    formation.controller r_x, r_yz. T = the run's duration (--duration or the scenario's duration_s).
  - J0: with --linear SCENARIO (the paper's definition), J of that scenario run once with the same duration
    (case folder DIR/cases/linear, only duration_s replaced); without it, J of the full simulation at the
    reference density (--reference, default 1e-11 kg/m^3; added to the runs if missing), so J/J0 = 1 there.
    J/J_ref (against the reference case) is always in the table when that case ran.
  - |e_r| = |deviation[0..2]|, |e_v| = |deviation[3..5]| (worst deputy): initial, final, and the peak of |e_r|
    over the first orbit [t0, t0 + P] and over the last orbit [t_end - P, t_end] (P = 2 pi sqrt(a^3/mu) of the
    chief's orbit, or --orbit-period).
  - growth = peak |e_r| over the last orbit / peak over the first orbit (max over deputies). When the run is
    shorter than two orbits: the ratio final / initial of the phase-free HCW extent of e (hcw_extent(): the HCW
    constants of the free motion through e, eq. 2-3, as along-track semi-axis, cross-track amplitude,
    along-track offset and drift per orbit in metres; constant along a free motion) — |e_r| itself swings by x2
    within an orbit (100 m at t = 0, 200 m a quarter orbit later in the paper's manoeuvre). growth_basis says
    which. All metrics use the samples with t <= T.
  - Verdict (the criterion): "converges" if growth < 1, "diverges" if growth >= 1 or the deviation is not finite
    (the last orbit's error is no smaller than the first orbit's: the controller does not bring the deputy
    towards the reference). "failed" when the case did not run or has no telemetry (its error is in the table).
  - Threshold: the highest diverging density rho_d and the lowest converging density above it rho_c bracket
    it; the estimate is where log(growth) interpolated linearly in log(rho) between them crosses 0 (growth = 1),
    or the geometric mean of the bracket when that is not possible. "non-monotone" is noted when a converging
    density lies below rho_d.
Outputs: DIR/table.csv, DIR/table.md, DIR/summary.json, DIR/density_mismatch.png (J/J0 against the assumed
density, log x, like Fig. 21, with the reference and the threshold), DIR/deviation_norms.png (|e_r|(t) of every
case, like Fig. 22). The last line printed is
  threshold rho=<number> (diverges below, converges above)
or a sentence saying why there is no threshold in the range. Exit status 0; 1 when a case failed (the tables are
still written for the others); 2 for a usage error.

Only the Python standard library, numpy and matplotlib (Agg backend) are used; PyYAML is used when present to
check the substituted scenario and read the chief's orbit, else a small line parser does.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEFAULT_DENSITIES = [5e-12, 7e-12, 8e-12, 9e-12, 1e-11, 1.2e-11, 1.5e-11, 2e-11, 3e-11]
DEFAULT_REFERENCE = 1e-11
TOPIC = "cs/formation_telemetry"
CSV_NAME = "cs_formation_telemetry.csv"
LINEAR_CASE = "linear"
DPI = 110
MU_DEFAULT = 3.986004418e14
MEAN_EARTH_RADIUS_DEFAULT = 6371e3


# ----------------------------------------------------------------------------------------------------------------
# Scenario text: block-aware substitution of one key
# ----------------------------------------------------------------------------------------------------------------
class ScenarioTextError(Exception):
    pass


def density_name(rho):
    """Case folder name of a density: 7e-12, 1e-11, 1.2e-11."""
    return f"{rho:.6g}"


def _indent(line):
    return len(line) - len(line.lstrip(" "))


def _content(line):
    s = line.strip()
    return s != "" and not s.startswith("#")


def _block(lines, i):
    """(first, end) line indices of the block under the key on line i: the lines after it up to the first content
    line indented no deeper than that key."""
    ind = _indent(lines[i])
    j = i + 1
    while j < len(lines) and not (_content(lines[j]) and _indent(lines[j]) <= ind):
        j += 1
    return i + 1, j


def _child(lines, lo, hi, key):
    """Index of the direct child `key:` in lines[lo:hi] (the block's own indentation), or None; several -> error."""
    child_ind = next((_indent(lines[j]) for j in range(lo, hi) if _content(lines[j])), None)
    if child_ind is None:
        return None
    pat = re.compile(r"^ {%d}%s\s*:(\s|$)" % (child_ind, re.escape(key)))
    hits = [j for j in range(lo, hi) if pat.match(lines[j])]
    if len(hits) > 1:
        raise ScenarioTextError(f"key '{key}' appears {len(hits)} times in the block (lines "
                                f"{', '.join(str(h + 1) for h in hits)})")
    return hits[0] if hits else None


def _top_level(lines, key):
    pat = re.compile(r"^%s\s*:(\s|$)" % re.escape(key))
    hits = [j for j, line in enumerate(lines) if pat.match(line)]
    if len(hits) > 1:
        raise ScenarioTextError(f"top-level key '{key}' appears {len(hits)} times")
    return hits[0] if hits else None


_SCALAR_LINE = re.compile(r"^(?P<head>\s*[\w.-]+\s*:[ \t]*)(?P<value>[^#\s][^#]*?)(?P<tail>[ \t]*(#.*)?)$")


def _replace_scalar(line, value):
    m = _SCALAR_LINE.match(line)
    if not m:
        raise ScenarioTextError(f"cannot read the value of: {line.strip()!r}")
    return m.group("head") + value + m.group("tail")


def find_path(text, path):
    """Line index of the key at path (a list of mapping keys from the top level), or None. Raises
    ScenarioTextError for a flow-style parent."""
    lines = text.split("\n")
    i = _top_level(lines, path[0])
    for key in path[1:]:
        if i is None:
            return None
        if "{" in lines[i].split("#", 1)[0]:
            raise ScenarioTextError(f"'{lines[i].strip()}' is a flow mapping; write it as a block to let the "
                                    "study substitute its keys")
        lo, hi = _block(lines, i)
        i = _child(lines, lo, hi, key)
    return i


def get_scalar(text, path, default=None):
    """The scalar text at path (comment stripped), or default."""
    try:
        i = find_path(text, path)
    except ScenarioTextError:
        return default
    if i is None:
        return default
    m = _SCALAR_LINE.match(text.split("\n")[i])
    return m.group("value").strip() if m else default


def set_assumed_density(text, rho):
    """The scenario text with formation.controller.assumed_density_kg_m3 set to rho (that line only)."""
    lines = text.split("\n")
    path = ["formation", "controller", "assumed_density_kg_m3"]
    i = find_path(text, path)
    if i is None:
        if _top_level(lines, "formation") is None:
            raise ScenarioTextError("the scenario has no top-level 'formation:' block")
        if find_path(text, ["formation", "controller"]) is None:
            raise ScenarioTextError("the scenario has no 'formation: controller:' block")
        if find_path(text, ["formation", "controller", "k_m_s2"]) is not None:
            raise ScenarioTextError("the scenario's formation controller gives k_m_s2, not "
                                    "assumed_density_kg_m3: replace k_m_s2 by assumed_density_kg_m3 to sweep it")
        raise ScenarioTextError("the scenario has no 'formation: controller: assumed_density_kg_m3:' key "
                                "(it would default to 1e-11): add it to sweep it")
    lines[i] = _replace_scalar(lines[i], density_name(rho))
    return "\n".join(lines)


def set_duration(text, duration_s):
    """The scenario text with the top-level duration_s set (appended when the scenario has none)."""
    lines = text.split("\n")
    i = _top_level(lines, "duration_s")
    value = f"{duration_s:.10g}"
    if i is None:
        return text.rstrip("\n") + f"\n\n# Added by tools/sweep/density_mismatch_study.py (--duration)\n" \
                                   f"duration_s: {value}\n"
    lines[i] = _replace_scalar(lines[i], value)
    return "\n".join(lines)


def case_scenario(text, rho, duration_s=None, source=""):
    out = set_assumed_density(text, rho)
    if duration_s is not None:
        out = set_duration(out, duration_s)
    note = (f"# Generated by tools/sweep/density_mismatch_study.py from {source}: only "
            f"formation.controller.assumed_density_kg_m3 = {density_name(rho)}"
            + (f" and duration_s = {duration_s:.10g}" if duration_s is not None else "") + " changed.\n")
    out = note + out
    check_scenario_text(out, rho, duration_s)
    return out


def linear_scenario(text, duration_s, source=""):
    out = set_duration(text, duration_s)
    note = (f"# Generated by tools/sweep/density_mismatch_study.py from {source}: the J0 case (only "
            f"duration_s = {duration_s:.10g} changed).\n")
    return note + out


def _num(x, default=None):
    if x is None:
        return default
    try:
        return float(str(x).strip())
    except ValueError:
        return default


def check_scenario_text(text, rho, duration_s):
    """With PyYAML: the substituted keys read back as intended (guards the text substitution)."""
    try:
        import yaml  # Debian python3-yaml; optional
    except ImportError:
        return
    doc = yaml.safe_load(text)
    got = _num(((doc.get("formation") or {}).get("controller") or {}).get("assumed_density_kg_m3"))
    if got is None or abs(got - rho) > 1e-9 * rho:
        raise ScenarioTextError(f"after substitution formation.controller.assumed_density_kg_m3 reads {got!r}, "
                                f"not {rho!r}")
    if duration_s is not None and abs(_num(doc.get("duration_s"), -1) - duration_s) > 1e-9 * duration_s:
        raise ScenarioTextError(f"after substitution duration_s reads {doc.get('duration_s')!r}")


def scenario_params(text):
    """What the analysis needs from a (case) scenario: r_x, r_yz, the assumed density, duration_s, the chief's
    orbit period. Values the line parser cannot find are None."""
    p = {
        "r_x": _num(get_scalar(text, ["formation", "controller", "r_x"])),
        "r_yz": _num(get_scalar(text, ["formation", "controller", "r_yz"])),
        "assumed_density_kg_m3": _num(get_scalar(text, ["formation", "controller", "assumed_density_kg_m3"])),
        "controller_period_s": _num(get_scalar(text, ["formation", "controller", "period_s"])),
        "duration_s": _num(get_scalar(text, ["duration_s"])),
        "chief": get_scalar(text, ["formation", "chief"]),
    }
    mu = _num(get_scalar(text, ["constants", "mu_m3_s2"]), MU_DEFAULT)
    re_mean = _num(get_scalar(text, ["constants", "mean_earth_radius_m"]), MEAN_EARTH_RADIUS_DEFAULT)
    a = None
    try:
        import yaml
        doc = yaml.safe_load(text)
        sats = doc.get("satellites") or []
        chief = next((s for s in sats if str(s.get("id")) == str(p["chief"])), sats[0] if sats else None)
        el = ((chief or {}).get("orbit") or {}).get("elements") or {}
        if "a_m" in el:
            a = _num(el["a_m"])
        elif "altitude_m" in el:
            a = re_mean + _num(el["altitude_m"])
    except ImportError:
        clean = "\n".join(line.split("#", 1)[0] for line in text.splitlines())
        m = re.search(r"^\s+a_m\s*:\s*(\S+)", clean, re.M)
        if m:
            a = _num(m.group(1))
        else:
            m = re.search(r"^\s+altitude_m\s*:\s*(\S+)", clean, re.M)
            a = re_mean + _num(m.group(1)) if m else None
    p["orbit_period_s"] = 2 * math.pi * math.sqrt(a ** 3 / mu) if a else None
    return p


# ----------------------------------------------------------------------------------------------------------------
# Telemetry and the functional
# ----------------------------------------------------------------------------------------------------------------
def _cell(x):
    x = x.strip()
    if x in ("", "nan", "NaN"):
        return math.nan
    if x in ("true", "True"):
        return 1.0
    if x in ("false", "False"):
        return 0.0
    return float(x)


def read_telemetry(path):
    """{deputy_id: {"t": (n,), "step": (n,), "e": (n,6), "u": (n,3), "u_alloc": (n,3), "saturated": (n,)}},
    ordered by step (the last row of a step wins)."""
    with open(path, newline="") as f:
        rd = csv.reader(f)
        header = next(rd)
        names = [h.split(" (", 1)[0] for h in header]
        rows = [r for r in rd if len(r) > 1]
    col = {n: i for i, n in enumerate(names)}
    need = ["step", "t_s"] + [f"deviation[{i}]" for i in range(6)] + [f"u_commanded_m_s2[{i}]" for i in range(3)]
    missing = [n for n in need if n not in col]
    if missing:
        raise ValueError(f"{path}: columns missing: {', '.join(missing)}")
    kd = col.get("deputy_id")
    by_dep = {}
    for r in rows:
        dep = r[kd] if kd is not None else "deputy"
        by_dep.setdefault(dep, {})[int(r[col["step"]])] = r
    out = {}
    for dep, by_step in by_dep.items():
        steps = sorted(by_step)
        rs = [by_step[s] for s in steps]
        def mat(fmt, n):
            return np.array([[_cell(r[col[fmt.format(i)]]) if fmt.format(i) in col else math.nan
                              for i in range(n)] for r in rs], dtype=float).reshape(len(rs), n)
        out[dep] = {
            "step": np.array(steps, dtype=np.int64),
            "t": np.array([_cell(r[col["t_s"]]) for r in rs], dtype=float),
            "e": mat("deviation[{}]", 6),
            "u": mat("u_commanded_m_s2[{}]", 3),
            "u_alloc": mat("u_allocated_m_s2[{}]", 3),
            "saturated": np.array([_cell(r[col["saturated"]]) if "saturated" in col else math.nan for r in rs]),
        }
    return out


def trapezoid(t, f):
    t, f = np.asarray(t, dtype=float), np.asarray(f, dtype=float)
    if len(t) < 2:
        return 0.0
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t)))


def lqr_functional(t, e, u, r_x, r_yz, t_end=None):
    """J = ∫_0^T (e^T Q e + u^T R u) dt by the trapezoid rule over the samples with 0 <= t <= T, Q = I6,
    R = diag(r_x, r_yz, r_yz). Returns (J, J_state, J_control)."""
    t = np.asarray(t, dtype=float)
    m = t >= 0
    if t_end is not None:
        m &= t <= t_end * (1 + 1e-12) + 1e-9
    t, e, u = t[m], np.asarray(e, dtype=float)[m], np.asarray(u, dtype=float)[m]
    r = np.array([r_x, r_yz, r_yz], dtype=float)
    fe = np.sum(e * e, axis=1)
    fu = np.sum(u * u * r, axis=1)
    je, ju = trapezoid(t, fe), trapezoid(t, fu)
    return je + ju, je, ju


def hcw_extent(e, omega):
    """Phase-free size of deviations e (n,6) = (x, y, z, vx, vy, vz) in the chief's LVLH frame (x along track, y
    orbit normal, z radial; [AERO] eq. 1-3): the HCW constants of the free motion through each e (eq. 3 with
    t0 = the sample's time: c1 = 2z + vx/w, c2 = vz/w, c3 = -(2vx/w + 3z), c4 = x - 2vz/w, c5 = vy/w, c6 = y)
    combined as sqrt((2 sqrt(c2² + c3²))² + c5² + c6² + c4² + (6 pi c1)²), m: the along-track semi-axis of the
    in-plane ellipse, the cross-track amplitude, the along-track offset and the drift per orbit. It is constant
    along a free HCW motion, so it compares deviations of any phase."""
    e = np.atleast_2d(np.asarray(e, dtype=float))
    x, y, z, vx, vy, vz = e.T
    c1 = 2 * z + vx / omega
    c2 = vz / omega
    c3 = -(2 * vx / omega + 3 * z)
    c4 = x - 2 * vz / omega
    c5, c6 = vy / omega, y
    return np.sqrt(4 * (c2 ** 2 + c3 ** 2) + c5 ** 2 + c6 ** 2 + c4 ** 2 + (6 * math.pi * c1) ** 2)


def growth_metrics(t, e, period_s):
    """|e_r|, |e_v| metrics of one deputy: initial/final, peaks over the first and the last orbit, growth and its
    basis (see the module docstring)."""
    t = np.asarray(t, dtype=float)
    e = np.asarray(e, dtype=float)
    er = np.linalg.norm(e[:, :3], axis=1)
    ev = np.linalg.norm(e[:, 3:6], axis=1)
    res = {"initial_e_r_m": float(er[0]), "final_e_r_m": float(er[-1]), "initial_e_v_m_s": float(ev[0]),
           "final_e_v_m_s": float(ev[-1]), "max_e_r_m": float(np.max(er)), "t0_s": float(t[0]),
           "t_end_s": float(t[-1]), "finite": bool(np.all(np.isfinite(e)))}
    if period_s:
        h = hcw_extent(e[[0, -1]], 2 * math.pi / period_s)
        res["initial_hcw_extent_m"], res["final_hcw_extent_m"] = float(h[0]), float(h[1])
    else:
        res["initial_hcw_extent_m"] = res["final_hcw_extent_m"] = None
    span = t[-1] - t[0]
    if period_s and span >= 2 * period_s:
        first = t <= t[0] + period_s
        last = t >= t[-1] - period_s
        res["peak_e_r_first_orbit_m"] = float(np.max(er[first]))
        res["peak_e_r_last_orbit_m"] = float(np.max(er[last]))
        res["growth"] = _ratio(res["peak_e_r_last_orbit_m"], res["peak_e_r_first_orbit_m"])
        res["growth_basis"] = "peak |e_r| last orbit / first orbit"
    else:
        res["peak_e_r_first_orbit_m"] = None
        res["peak_e_r_last_orbit_m"] = None
        if period_s:
            res["growth"] = _ratio(res["final_hcw_extent_m"], res["initial_hcw_extent_m"])
            res["growth_basis"] = "HCW extent final / initial (run shorter than 2 orbits)"
        else:
            res["growth"] = _ratio(res["final_e_r_m"], res["initial_e_r_m"])
            res["growth_basis"] = "|e_r| final / initial (run shorter than 2 orbits, no orbit period)"
    return res


def _ratio(a, b):
    if not (math.isfinite(a) and math.isfinite(b)):
        return math.nan
    if b == 0:
        return math.inf if a > 0 else 1.0
    return a / b


def verdict(growth, finite=True):
    """The criterion: converges iff the deviation is finite and growth < 1."""
    if not finite or growth is None or not math.isfinite(growth) or growth >= 1:
        return "diverges"
    return "converges"


def _badness(g):
    """Order of the deputies for the case's worst one: a non-finite deviation, then the largest growth."""
    gr = g["growth"]
    return (0 if g["finite"] else 1, math.inf if gr is None or not math.isfinite(gr) else gr)


def analyse_case(telemetry, params, t_end=None, period_s=None):
    """The case's row from its telemetry ({deputy: arrays}) and parameters (scenario_params)."""
    r_x, r_yz = params.get("r_x"), params.get("r_yz")
    if r_x is None or r_yz is None:
        raise ValueError("formation.controller r_x / r_yz not found in the case scenario")
    period = period_s or params.get("orbit_period_s")
    T = t_end if t_end is not None else params.get("duration_s")
    res = {"J": 0.0, "J_state": 0.0, "J_control": 0.0, "J_allocated": 0.0, "deputies": {}, "samples": 0}
    worst = None
    sat = []
    for dep in sorted(telemetry):
        d = telemetry[dep]
        if len(d["t"]) == 0:
            continue
        j, je, ju = lqr_functional(d["t"], d["e"], d["u"], r_x, r_yz, T)
        ja, _, _ = lqr_functional(d["t"], d["e"], d["u_alloc"], r_x, r_yz, T)
        in_t = d["t"] <= T * (1 + 1e-12) + 1e-9 if T is not None else np.ones(len(d["t"]), dtype=bool)
        if not in_t.any():
            continue
        g = growth_metrics(d["t"][in_t], d["e"][in_t], period)
        g.update({"J": j, "J_state": je, "J_control": ju, "J_allocated": ja, "samples": int(in_t.sum())})
        s = d["saturated"][in_t]
        s = s[np.isfinite(s)]
        g["saturated_fraction"] = float(np.mean(s)) if len(s) else None
        sat.extend(s.tolist())
        res["deputies"][dep] = g
        res["J"] += j
        res["J_state"] += je
        res["J_control"] += ju
        res["J_allocated"] += ja
        res["samples"] += g["samples"]
        if worst is None or _badness(g) > _badness(worst):
            worst = g
    if worst is None:
        raise ValueError("no formation telemetry samples")
    for k in ("initial_e_r_m", "final_e_r_m", "final_e_v_m_s", "initial_e_v_m_s", "max_e_r_m",
              "peak_e_r_first_orbit_m", "peak_e_r_last_orbit_m", "initial_hcw_extent_m", "final_hcw_extent_m",
              "growth", "growth_basis", "t0_s", "t_end_s"):
        res[k] = worst[k]
    res["finite"] = all(g["finite"] for g in res["deputies"].values())
    res["saturated_fraction"] = float(np.mean(sat)) if sat else None
    res["T_s"] = T
    res["orbit_period_s"] = period
    res["verdict"] = verdict(res["growth"], res["finite"])
    t_end_min = min(g["t_end_s"] for g in res["deputies"].values())
    if T is not None and t_end_min < T - max(2 * (params.get("controller_period_s") or 10), 1):
        res["incomplete"] = f"telemetry ends at t = {t_end_min:g} s < T = {T:g} s"
    return res


def estimate_threshold(points):
    """points: [(rho, verdict, growth)] of the cases that ran. Returns a dict: found, rho, bracket, method,
    monotone, message (the last line to print)."""
    pts = sorted((float(r), v, g) for r, v, g in points if v in ("converges", "diverges"))
    div = [p for p in pts if p[1] == "diverges"]
    conv = [p for p in pts if p[1] == "converges"]
    lo, hi = (pts[0][0], pts[-1][0]) if pts else (None, None)
    rng = f"{lo:.3g}..{hi:.3g} kg/m^3" if pts else "(no case)"
    if not pts:
        return {"found": False, "message": "no threshold: no case has telemetry to judge"}
    if not div:
        return {"found": False, "range": [lo, hi],
                "message": f"no threshold in {rng}: every case converges (the threshold is below {lo:.3g})"}
    hi_div = max(div)
    above = [p for p in conv if p[0] > hi_div[0]]
    if not above:
        if not conv:
            return {"found": False, "range": [lo, hi],
                    "message": f"no threshold in {rng}: every case diverges (the threshold is above {hi:.3g})"}
        return {"found": False, "range": [lo, hi],
                "message": f"no threshold in {rng}: the highest density {hi_div[0]:.3g} diverges while "
                           f"{', '.join(f'{p[0]:.3g}' for p in conv)} converge (not the pattern of [AERO] "
                           "Fig. 21)"}
    lo_conv = min(above)
    monotone = not any(p[0] < hi_div[0] for p in conv)
    rd, gd = hi_div[0], hi_div[2]
    rc, gc = lo_conv[0], lo_conv[2]
    if all(x is not None and math.isfinite(x) and x > 0 for x in (gd, gc)) and gd >= 1 > gc:
        ld, lc = math.log(gd), math.log(gc)
        x = math.log(rd) + (0 - ld) * (math.log(rc) - math.log(rd)) / (lc - ld)
        rho, method = math.exp(x), "log(growth) linear in log(rho) between the bracket, growth = 1"
    else:
        rho, method = math.sqrt(rd * rc), "geometric mean of the bracket"
    res = {"found": True, "rho": rho, "bracket": [rd, rc], "method": method, "monotone": monotone,
           "range": [lo, hi],
           "message": f"threshold rho={rho:.4g} (diverges below, converges above)"}
    if not monotone:
        res["note"] = (f"non-monotone: converging case(s) below {rd:.3g}: "
                       + ", ".join(f"{p[0]:.3g}" for p in conv if p[0] < rd))
    return res


# ----------------------------------------------------------------------------------------------------------------
# Running the cases
# ----------------------------------------------------------------------------------------------------------------
_SAY = threading.Lock()


def say(line):
    with _SAY:
        sys.stdout.write(line + "\n")
        sys.stdout.flush()


class Runner:
    def __init__(self, exe, timeout, retries, delete_recordings=False, stall_timeout=300):
        self.exe, self.timeout, self.retries = exe, timeout, retries
        self.stall_timeout = stall_timeout
        self.delete_recordings = delete_recordings
        self.retried = []
        self.lock = threading.Lock()
        self.procs = set()
        self.stop = threading.Event()
        self.done = 0
        self.total = 0

    def _call(self, argv, log_path, progress_log=None):
        """Run argv with its output appended to log_path; its exit status, or "timeout ..." / "stalled ..." when
        it was stopped: after --timeout s, or (with progress_log, the supervisor's log) when the simulated time
        the supervisor reports once a second has not advanced for --stall-timeout s."""
        with open(log_path, "ab") as log:
            log.write(("$ " + " ".join(argv) + "\n").encode())
            log.flush()
            p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
            with self.lock:
                self.procs.add(p)
            start = last_progress = time.monotonic()
            last_t = None
            rc = None
            try:
                while rc is None:
                    try:
                        rc = p.wait(timeout=2.0)
                        break
                    except subprocess.TimeoutExpired:
                        pass
                    now = time.monotonic()
                    why = None
                    if self.timeout and self.timeout > 0 and now - start > self.timeout:
                        why = f"timeout after {self.timeout:g} s"
                    elif progress_log and self.stall_timeout and self.stall_timeout > 0:
                        t = supervisor_sim_time(progress_log)
                        if t is not None and t != last_t:
                            last_t, last_progress = t, now
                        elif now - last_progress > self.stall_timeout:
                            why = (f"stalled: no progress for {self.stall_timeout:g} s (at t = "
                                   f"{'?' if last_t is None else format(last_t, 'g')} s)")
                    if why:
                        p.send_signal(signal.SIGINT)     # `constellation run` stops its processes on SIGINT
                        try:
                            p.wait(timeout=30)
                        except subprocess.TimeoutExpired:
                            p.kill()
                            p.wait()
                        rc = why
            finally:
                with self.lock:
                    self.procs.discard(p)
        if isinstance(rc, str):
            with open(log_path, "a") as log:
                log.write(f"density_mismatch_study: stopped the command: {rc}\n")
        return rc

    def interrupt(self):
        self.stop.set()
        with self.lock:
            procs = list(self.procs)
        for p in procs:
            try:
                p.send_signal(signal.SIGINT)
            except ProcessLookupError:
                pass

    def run_case(self, name, case_dir, domain):
        """Run + export one case; returns (name, ok, message, timings). A failure does not stop the others."""
        if self.stop.is_set():
            return name, False, "not started (interrupted)", {}
        log = os.path.join(case_dir, "run.log")
        scen = os.path.join(case_dir, "scenario.yaml")
        say(f"  start   {name:<8} domain {domain}")
        t0 = time.monotonic()
        attempts = 0
        while True:
            attempts += 1
            rc = self._call([self.exe, "run", scen, "--out", case_dir, "--domain", str(domain), "--quiet"], log,
                            progress_log=os.path.join(case_dir, "logs", "supervisor.log"))
            # A run that hangs (the wheel sweep saw one stuck at t = 0) is stopped by the timeout or the stall
            # watchdog and, up to --retries times, started again; any other failure is final.
            if not isinstance(rc, str) or attempts > self.retries or self.stop.is_set():
                break
            say(f"  retry   {name:<8} ({rc}; attempt {attempts + 1})")
            with self.lock:
                self.retried.append(name)
            for stale in ("recording.mcap", "summary.json", "logs"):
                path = os.path.join(case_dir, stale)
                if os.path.isdir(path):
                    shutil.rmtree(path)
                elif os.path.exists(path):
                    os.remove(path)
        t_run = time.monotonic() - t0
        tm = {"run_s": t_run, "attempts": attempts}
        rec = os.path.join(case_dir, "recording.mcap")
        if rc != 0 or not os.path.exists(os.path.join(case_dir, "summary.json")) or not os.path.exists(rec):
            why = rc if isinstance(rc, str) else (f"exit status {rc}" if rc != 0 else "no summary.json/recording.mcap")
            msg = f"constellation run failed ({why}" + (f", {attempts} attempts)" if attempts > 1 else ")")
            say(f"  FAILED  {name:<8} {msg}; log {log}")
            return name, False, msg, tm
        t1 = time.monotonic()
        rc = self._call([self.exe, "export", rec, "--csv", os.path.join(case_dir, "csv"), "--topics", TOPIC], log)
        tm["export_s"] = time.monotonic() - t1
        if rc != 0:
            msg = f"constellation export failed (exit status {rc})"
            say(f"  FAILED  {name:<8} {msg}; log {log}")
            return name, False, msg, tm
        if not os.path.exists(os.path.join(case_dir, "csv", CSV_NAME)):
            msg = f"the recording has no {TOPIC} samples (no formation telemetry)"
            say(f"  FAILED  {name:<8} {msg}")
            return name, False, msg, tm
        if self.delete_recordings:
            os.remove(rec)
        with self.lock:
            self.done += 1
            n = self.done
        say(f"  [{n:2d}/{self.total}] {name:<8} done: run {t_run:6.1f} s, export {tm['export_s']:5.1f} s")
        return name, True, "ok", tm


_SIM_TIME = re.compile(rb"t = (\S+) s of ")


def supervisor_sim_time(path):
    """The last simulated time the supervisor's log reports ("supervisor: t = 120 s of 600 s, ..."), or None."""
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(max(0, size - 4096))
            hits = _SIM_TIME.findall(f.read())
    except OSError:
        return None
    return _num(hits[-1].decode(errors="replace")) if hits else None


def find_constellation(arg):
    if arg:
        return os.path.abspath(arg)
    exe = shutil.which("constellation")
    if exe:
        return exe
    here = os.path.dirname(os.path.abspath(__file__))
    cand = os.path.normpath(os.path.join(here, "..", "..", "build", "release", "bin", "constellation"))
    if os.path.exists(cand):
        return cand
    raise SystemExit("error: no `constellation` on PATH; give --constellation PATH")


def tail(path, n=30):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-n:])
    except OSError as e:
        return f"(no log: {e})"


def json_safe(x):
    if isinstance(x, float):
        return None if math.isnan(x) else ("inf" if math.isinf(x) else x)
    if isinstance(x, (np.floating,)):
        return json_safe(float(x))
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return x


# ----------------------------------------------------------------------------------------------------------------
# Output
# ----------------------------------------------------------------------------------------------------------------
TABLE_COLUMNS = ["assumed_density_kg_m3", "case", "status", "verdict", "J", "J_over_J0", "J_over_J_ref",
                 "J_state", "J_control", "J_allocated", "T_s", "t_end_s", "samples", "saturated_fraction",
                 "initial_e_r_m", "final_e_r_m", "final_e_v_m_s", "peak_e_r_first_orbit_m",
                 "peak_e_r_last_orbit_m", "initial_hcw_extent_m", "final_hcw_extent_m", "growth", "growth_basis",
                 "run_s", "error"]


def fmt(x, spec=".4g"):
    if x is None:
        return "—"
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf"
    if isinstance(x, (int, float)):
        return format(x, spec)
    return str(x)


def write_tables(out, results, j0, threshold, args_text):
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(TABLE_COLUMNS)
        for r in results:
            row = []
            for c in TABLE_COLUMNS:
                x = r.get(c)
                if c == "run_s":
                    x = (r.get("timings") or {}).get("run_s")
                row.append("" if x is None else (repr(float(x)) if isinstance(x, float) else str(x)))
            w.writerow(row)
    lines = [
        "### Density-mismatch study ([AERO] §3.3, Fig. 21)",
        "",
        args_text,
        "",
        f"J = ∫_0^T (eᵀe + uᵀRu) dt ([AERO] eq. 13 with a finite T; Q = I, R = diag(r_x, r_yz, r_yz), u = the "
        f"LQR's commanded u), trapezoid rule over the controller steps, summed over the deputies. "
        f"J0 = {j0['description']}" + (f" = {j0['J']:.6g}." if j0.get("J") is not None else " (not available)."),
        "Verdict: converges iff growth < 1 (growth = peak |e_r| over the last orbit / over the first orbit; "
        "for runs shorter than two orbits the final / initial phase-free HCW extent of e).",
        "",
        "| assumed ρ (kg/m³) | verdict | J | J/J0 | J/J_ref | final \\|e_r\\| (m) | final \\|e_v\\| (m/s) | "
        "peak \\|e_r\\| 1st orbit (m) | peak \\|e_r\\| last orbit (m) | growth | saturated | run (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        if r["status"] != "ok":
            lines.append(f"| {r['case']} | **failed** | — | — | — | — | — | — | — | — | — | "
                         f"{fmt((r.get('timings') or {}).get('run_s'), '.0f')} |")
            continue
        sat = r.get("saturated_fraction")
        lines.append(
            f"| {r['case']} | {r['verdict']} | {fmt(r['J'])} | {fmt(r.get('J_over_J0'), '.3f')} | "
            f"{fmt(r.get('J_over_J_ref'), '.3f')} | {fmt(r['final_e_r_m'], '.3g')} | "
            f"{fmt(r['final_e_v_m_s'], '.3g')} | {fmt(r['peak_e_r_first_orbit_m'], '.4g')} | "
            f"{fmt(r['peak_e_r_last_orbit_m'], '.4g')} | {fmt(r['growth'], '.3f')} | "
            f"{'—' if sat is None else f'{100 * sat:.1f} %'} | {fmt((r.get('timings') or {}).get('run_s'), '.0f')} |")
    failed = [r for r in results if r["status"] != "ok"]
    if failed:
        lines += ["", "Failed cases:"]
        lines += [f"- {r['case']}: {r.get('error')}" for r in failed]
    notes = [r for r in results if r.get("incomplete")]
    if notes:
        lines += ["", "Incomplete telemetry:"] + [f"- {r['case']}: {r['incomplete']}" for r in notes]
    lines += ["", f"**{threshold['message']}**"]
    if threshold.get("found"):
        lines.append(f"(bracket {threshold['bracket'][0]:.3g}–{threshold['bracket'][1]:.3g} kg/m³; "
                     f"{threshold['method']})")
    if threshold.get("note"):
        lines.append(f"Note: {threshold['note']}")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def plot_ratio(out, results, reference, threshold, j0, title):
    ok = [r for r in results if r["status"] == "ok" and r.get("density") is not None]
    fig, ax = plt.subplots(figsize=(9, 5.5))
    key = "J_over_J0" if j0.get("J") else "J"
    ylab = "J / J0" if key == "J_over_J0" else "J (J0 not available)"
    ys = [r.get(key) for r in ok]
    finite = [y for y in ys if y is not None and math.isfinite(y) and y > 0]
    if ok:
        rho = np.array([r["density"] for r in ok])
        y = np.array([np.nan if v is None else v for v in ys], dtype=float)
        order = np.argsort(rho)
        ax.plot(rho[order], y[order], color="0.5", lw=1.0, zorder=1)
        for verdict_name, style in (("converges", dict(marker="o", color="tab:green")),
                                    ("diverges", dict(marker="X", color="tab:red"))):
            m = np.array([r["verdict"] == verdict_name for r in ok])
            if m.any():
                ax.scatter(rho[m], y[m], s=55, zorder=3, label=verdict_name, **style)
    if finite and max(finite) / min(finite) > 30:
        ax.set_yscale("log")
    ax.set_xscale("log")
    ax.axvline(reference, color="tab:blue", ls=":", lw=1.2, label=f"reference ρ = {reference:.3g}")
    if threshold.get("found"):
        a, b = threshold["bracket"]
        ax.axvspan(a, b, color="tab:red", alpha=0.08, zorder=0)
        ax.axvline(threshold["rho"], color="tab:red", ls="--", lw=1.2,
                   label=f"threshold ≈ {threshold['rho']:.3g}")
    if j0.get("J"):
        ax.axhline(1.0, color="0.3", lw=0.7)
    failed = [r["case"] for r in results if r["status"] != "ok"]
    if failed:
        ax.text(0.01, 0.01, "failed: " + ", ".join(failed), transform=ax.transAxes, fontsize=8, color="tab:red")
    ax.set_xlabel("density assumed by the controller ρ (kg/m³, log)")
    ax.set_ylabel(ylab)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.35)
    ax.legend(fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "density_mismatch.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_deviations(out, telemetry_of, results, title, t_end=None):
    fig, ax = plt.subplots(figsize=(11, 5.5))
    cmap = plt.get_cmap("viridis")
    ok = [r for r in results if r["status"] == "ok" and r["case"] in telemetry_of]
    dens = [r for r in ok if r.get("density") is not None]
    for i, r in enumerate(ok):
        tel = telemetry_of[r["case"]]
        if r.get("density") is None:
            style = dict(color="black", ls="--", lw=1.2)
        else:
            k = dens.index(r)
            style = dict(color=cmap(0.85 * k / max(1, len(dens) - 1)), lw=1.0,
                         ls="-" if r["verdict"] == "converges" else ":")
        for j, dep in enumerate(sorted(tel)):
            d = tel[dep]
            m = d["t"] <= t_end * (1 + 1e-12) + 1e-9 if t_end is not None else np.ones(len(d["t"]), dtype=bool)
            er = np.linalg.norm(d["e"][m, :3], axis=1)
            lab = f"{r['case']} ({r['verdict']})" if j == 0 else None
            ax.semilogy(d["t"][m] / 3600.0, np.maximum(er, 1e-6), label=lab, **style)
    ax.set_xlabel("t (h)")
    ax.set_ylabel("|e_r| = |r − r_d| (m, log; dotted = diverges)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.35)
    if ok:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    else:
        ax.text(0.5, 0.5, "no case with telemetry", transform=ax.transAxes, ha="center")
    fig.tight_layout()
    path = os.path.join(out, "deviation_norms.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------------------------------------------
def parse_densities(text):
    out = []
    for x in text.split(","):
        x = x.strip()
        if not x:
            continue
        v = float(x)
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"density {x!r} must be > 0")
        out.append(v)
    if not out:
        raise ValueError("no density given")
    return out


def read_case_json(case_dir):
    try:
        with open(os.path.join(case_dir, "case.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("scenario", help="formation scenario YAML (e.g. scenarios/formation-full-340km.yaml)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--densities", help="comma list of assumed densities, kg/m^3 (default "
                    + ",".join(density_name(d) for d in DEFAULT_DENSITIES) + ")")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    ap.add_argument("--duration", type=float, help="simulated seconds T (default: the scenario's duration_s)")
    ap.add_argument("--domain-base", type=int, default=120,
                    help="DDS domain of case i is BASE + i (default 120)")
    ap.add_argument("--constellation", help="constellation executable (default: on PATH, else build/release/bin)")
    ap.add_argument("--reference", type=float, default=DEFAULT_REFERENCE,
                    help="reference assumed density, kg/m^3 (default 1e-11): J0 without --linear, and marked")
    ap.add_argument("--linear", metavar="SCENARIO",
                    help="the linear case of [AERO] §3.2 (e.g. scenarios/formation-linear-340km.yaml): J0 = its J "
                         "over the same T (the paper's J0); run once as case 'linear'")
    ap.add_argument("--orbit-period", type=float, help="orbit period P for the growth criterion, s (default: "
                    "from the chief's orbit in the scenario)")
    ap.add_argument("--timeout", type=float, default=0,
                    help="per constellation call, s (default 0 = none)")
    ap.add_argument("--stall-timeout", type=float, default=300,
                    help="stop a run whose simulated time has not advanced for this long, s (default 300; 0 = "
                         "never)")
    ap.add_argument("--retries", type=int, default=1,
                    help="restarts of a run that timed out or stalled (default 1)")
    ap.add_argument("--delete-recordings", action="store_true",
                    help="delete each case's recording.mcap after its export (keeps csv/, logs/, run.log)")
    ap.add_argument("--analyse-only", action="store_true",
                    help="skip the runs; recompute the tables and plots from DIR/cases/* as they are")
    args = ap.parse_args(argv)

    try:
        densities = parse_densities(args.densities) if args.densities else None
    except ValueError as e:
        ap.error(f"--densities: {e}")
    if args.jobs < 1:
        ap.error("--jobs must be >= 1")
    if not (args.reference > 0):
        ap.error("--reference must be > 0")
    if args.duration is not None and not (args.duration > 0):
        ap.error("--duration must be > 0")
    out = os.path.abspath(args.out)
    cases_dir = os.path.join(out, "cases")
    try:
        with open(args.scenario) as f:
            text = f.read()
    except OSError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    linear_text = None
    if args.linear:
        try:
            with open(args.linear) as f:
                linear_text = f.read()
        except OSError as e:
            print(f"error: --linear: {e}", file=sys.stderr)
            return 2

    # The cases.
    if densities is None and args.analyse_only and os.path.isdir(cases_dir):
        densities = []
        for n in os.listdir(cases_dir):
            v = _num(n)
            if v is not None and v > 0:
                densities.append(v)
        if not densities:
            print(f"error: no case folders in {cases_dir}", file=sys.stderr)
            return 2
    if densities is None:
        densities = list(DEFAULT_DENSITIES)
    densities = sorted(set(densities))
    added_reference = False
    if not any(abs(d - args.reference) <= 1e-9 * args.reference for d in densities) and not args.linear \
            and not args.analyse_only:
        densities = sorted(densities + [args.reference])
        added_reference = True
    names = [density_name(d) for d in densities]
    if len(set(names)) != len(names):
        ap.error("two densities have the same 6-digit name")
    with_linear = bool(args.linear) or (args.analyse_only and os.path.isdir(os.path.join(cases_dir, LINEAR_CASE)))
    n_cases = len(densities) + (1 if with_linear else 0)
    if args.domain_base < 0 or args.domain_base + n_cases - 1 > 232:
        ap.error(f"--domain-base must keep every domain ({n_cases} cases) in 0..232")
    base_params = scenario_params(text)
    duration = args.duration if args.duration is not None else base_params["duration_s"]
    if duration is None:
        print("error: the scenario has no duration_s; give --duration", file=sys.stderr)
        return 2

    case_dirs = {density_name(d): os.path.join(cases_dir, density_name(d)) for d in densities}
    if with_linear:
        case_dirs[LINEAR_CASE] = os.path.join(cases_dir, LINEAR_CASE)
    order = [density_name(d) for d in densities] + ([LINEAR_CASE] if with_linear else [])
    domains = {n: args.domain_base + i for i, n in enumerate(order)}
    t_start = time.monotonic()
    status = {}
    interrupted = False
    exe = None
    if not args.analyse_only:
        # Scenario texts first: a scenario the study cannot substitute is a usage error before any run.
        texts = {}
        try:
            for d in densities:
                texts[density_name(d)] = case_scenario(text, d, args.duration, os.path.abspath(args.scenario))
        except ScenarioTextError as e:
            print(f"error: {args.scenario}: {e}", file=sys.stderr)
            return 2
        if with_linear:
            texts[LINEAR_CASE] = linear_scenario(linear_text, duration, os.path.abspath(args.linear))
        exe = find_constellation(args.constellation)
        os.makedirs(cases_dir, exist_ok=True)
        for n in order:
            d = case_dirs[n]
            if os.path.isdir(d):
                shutil.rmtree(d)
            os.makedirs(d)
            with open(os.path.join(d, "scenario.yaml"), "w") as f:
                f.write(texts[n])
        runner = Runner(exe, args.timeout, args.retries, args.delete_recordings, args.stall_timeout)
        runner.total = len(order)
        print(f"density study: {len(densities)} assumed densities "
              f"({', '.join(density_name(d) for d in densities)})" + (" + the linear case" if with_linear else "")
              + f" of {args.scenario}, T = {duration:g} s, {args.jobs} at a time, domains "
              f"{args.domain_base}..{args.domain_base + len(order) - 1}, {exe}", flush=True)
        if added_reference:
            print(f"note: the reference density {density_name(args.reference)} was added (J0 without --linear)")
        pool = ThreadPoolExecutor(max_workers=args.jobs)
        futs = [pool.submit(runner.run_case, n, case_dirs[n], domains[n]) for n in order]
        try:
            for fut in futs:
                name, ok, msg, tm = fut.result()
                status[name] = {"ok": ok, "message": msg, "timings": tm}
                with open(os.path.join(case_dirs[name], "case.json"), "w") as f:
                    json.dump({"case": name, "ok": ok, "error": None if ok else msg, "timings": tm,
                               "domain": domains[name]}, f, indent=2)
        except KeyboardInterrupt:
            print("\ninterrupted: stopping the runs", file=sys.stderr)
            runner.interrupt()
            pool.shutdown(wait=True)
            interrupted = True
        pool.shutdown(wait=True)
        if interrupted:
            return 130
    t_runs = time.monotonic() - t_start

    # Analysis.
    results, telemetry_of = [], {}
    for n in order:
        cdir = case_dirs[n]
        r = {"case": n, "density": None if n == LINEAR_CASE else _num(n)}
        r["assumed_density_kg_m3"] = r["density"]
        st = status.get(n) or {}
        cj = read_case_json(cdir)
        r["timings"] = st.get("timings") or cj.get("timings") or {}
        err = None
        if st and not st.get("ok"):
            err = st.get("message")
        elif not st and cj and not cj.get("ok", True):
            err = cj.get("error")
        csv_path = os.path.join(cdir, "csv", CSV_NAME)
        if err is None and not os.path.exists(csv_path):
            err = f"no {os.path.relpath(csv_path, out)}" + ("" if os.path.isdir(cdir) else " (no case folder)")
        if err is None:
            try:
                with open(os.path.join(cdir, "scenario.yaml")) as f:
                    ctext = f.read()
                params = scenario_params(ctext)
                if n == LINEAR_CASE:
                    r["assumed_density_kg_m3"] = params["assumed_density_kg_m3"]
                tel = read_telemetry(csv_path)
                res = analyse_case(tel, params, duration, args.orbit_period or base_params["orbit_period_s"])
                r.update(res)
                r["r_x"], r["r_yz"] = params["r_x"], params["r_yz"]
                r["status"] = "ok"
                telemetry_of[n] = tel
            except Exception as e:  # noqa: BLE001 - reported in the table with the case
                err = f"analysis failed: {e}"
        if err is not None:
            r["status"] = "failed"
            r["verdict"] = "failed"
            r["error"] = err
            log = os.path.join(cdir, "run.log")
            if os.path.exists(log) and not args.analyse_only:
                print(f"\nerror: case {n}: {err}; log {log}, its tail:\n{tail(log)}", file=sys.stderr)
        results.append(r)

    by_case = {r["case"]: r for r in results}
    ref_row = by_case.get(density_name(args.reference))
    j_ref = ref_row["J"] if ref_row and ref_row["status"] == "ok" else None
    if with_linear:
        lin = by_case.get(LINEAR_CASE)
        j0 = {"source": "linear", "J": lin["J"] if lin and lin["status"] == "ok" else None,
              "description": "J of the linear case of [AERO] §3.2 (no perturbations, constant density; "
                             f"{os.path.basename(args.linear) if args.linear else 'cases/linear'}) over the same T"}
    else:
        j0 = {"source": "reference", "J": j_ref,
              "description": f"J of the full simulation at the reference assumed density "
                             f"{density_name(args.reference)} kg/m³ (not the paper's J0: run with --linear for it)"}
    for r in results:
        if r["status"] == "ok":
            r["J_over_J0"] = r["J"] / j0["J"] if j0["J"] else None
            r["J_over_J_ref"] = r["J"] / j_ref if j_ref else None
    points = [(r["density"], r["verdict"], r.get("growth")) for r in results
              if r["status"] == "ok" and r["density"] is not None]
    threshold = estimate_threshold(points)

    # Outputs.
    os.makedirs(out, exist_ok=True)
    rx, ryz = base_params["r_x"], base_params["r_yz"]
    title = (f"{os.path.basename(args.scenario)}: J/J0 over T = {duration:g} s against the assumed density\n"
             f"(r_x = {fmt(rx, '.3g')}, r_yz = {fmt(ryz, '.3g')}; J0 = {j0['source']}; [AERO] Fig. 21)")
    args_text = (f"Scenario `{os.path.relpath(os.path.abspath(args.scenario))}`, T = {duration:g} s, r_x = "
                 f"{fmt(rx, '.3g')}, r_yz = {fmt(ryz, '.3g')}, orbit period P = "
                 f"{fmt(args.orbit_period or base_params['orbit_period_s'], '.1f')} s, reference "
                 f"{density_name(args.reference)} kg/m³.")
    write_tables(out, results, j0, threshold, args_text)
    figs = [plot_ratio(out, results, args.reference, threshold, j0, title),
            plot_deviations(out, telemetry_of, results,
                            f"{os.path.basename(args.scenario)}: |e_r|(t) per assumed density ([AERO] Fig. 22)",
                            duration)]
    wall = time.monotonic() - t_start
    summary = {
        "scenario": os.path.abspath(args.scenario), "linear_scenario": os.path.abspath(args.linear)
        if args.linear else None, "T_s": duration, "densities": densities, "reference": args.reference,
        "reference_added": added_reference, "jobs": args.jobs, "domain_base": args.domain_base,
        "domains": domains, "constellation": exe, "r_x": rx, "r_yz": ryz,
        "orbit_period_s": args.orbit_period or base_params["orbit_period_s"],
        "definitions": {
            "J": "[AERO] eq. 13 with finite T (§3.3): ∫_0^T (e^T Q e + u^T R u) dt, Q = I6, R = diag(r_x, r_yz, "
                 "r_yz), e = deviation (m, m/s), u = u_commanded_m_s2; trapezoid rule over the controller "
                 "steps; summed over the deputies. J_allocated: the same with u_allocated_m_s2.",
            "J0": j0["description"],
            "growth": "peak |e_r| over the last orbit / over the first orbit (max over deputies); "
                      "the final / initial HCW extent of e (hcw_extent) for runs shorter than two orbits",
            "verdict": "converges iff growth < 1 and the deviation is finite; else diverges",
            "threshold": "between the highest diverging and the lowest converging density above it; "
                         "log(growth) interpolated linearly in log(rho) to growth = 1 (else the geometric mean)"},
        "J0": j0, "J_ref": j_ref, "threshold": threshold,
        "wall_seconds": {"runs_and_exports": t_runs if not args.analyse_only else None, "total": wall},
        "results": results,
        "files": ["table.csv", "table.md", "summary.json"] + [os.path.basename(p) for p in figs],
    }
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(json_safe(summary), f, indent=2, allow_nan=False)
    for name in summary["files"]:
        print(f"wrote {os.path.join(out, name)}")
    for r in results:
        if r["status"] == "ok":
            print(f"  {r['case']:>8}: {r['verdict']:<9} J = {r['J']:.4g}  J/J0 = {fmt(r.get('J_over_J0'), '.3f')}"
                  f"  final |e_r| = {r['final_e_r_m']:.3g} m  growth = {fmt(r['growth'], '.3f')}")
        else:
            print(f"  {r['case']:>8}: FAILED ({r['error']})")
    if not args.analyse_only:
        print(f"wall time: {wall:.1f} s (runs + exports {t_runs:.1f} s)")
    short = [r["case"] for r in results if r["status"] == "ok" and "shorter" in str(r.get("growth_basis"))]
    if short:
        print(f"note: {', '.join(short)}: shorter than two orbits, judged by the HCW extent of e (final / initial)"
              " rather than the orbit peaks of |e_r|")
    if threshold.get("note"):
        print(f"note: {threshold['note']}")
    print(threshold["message"])
    return 1 if any(r["status"] != "ok" for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
