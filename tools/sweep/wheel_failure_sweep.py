#!/usr/bin/env python3
"""[WHEELS] §5 wheel-failure sweep: run a wheel scenario with no failure, every single-wheel failure and every
two-wheel failure, and tabulate the pointing errors over the scanning routes (the paper's Tables 1-2).

Usage:
  /usr/bin/python3 tools/sweep/wheel_failure_sweep.py SCENARIO --out DIR [--jobs N] [--at T] [--mode off|stuck]
      [--domain-base D] [--constellation PATH] [--cases a,b,...] [--roll-axis auto|x|y|z] [--satellite ID]
      [--timeout S] [--retries N] [--analyse-only]

For each case it writes DIR/cases/<case>/scenario.yaml (the scenario with its `failures:` block replaced), runs
`constellation run` on it (N runs at a time, each on its own DDS domain D + case index), exports
cs/adcs_telemetry, cs/satellite_state and cs/environment_sample to DIR/cases/<case>/csv/ and computes, over the
samples whose guidance_phase starts with "segment" (the routes):
  - per body axis, mean and standard deviation (population, ddof = 0) of the signed δφ (deg) and δω (deg/s),
    and the mean of |δφ_i|; the mean and peak of |δφ| (norm of the rotation vector);
  - "followed" = peak |δφ| over the routes < 0.1 deg;
  - the ADCS mode after the failure;
  - the realised peak roll angular acceleration during the slew phases: first differences of the body rate
    SatelliteState.omega_body_rad_s about the roll axis e_r over the control period T_u (adcs.period_s of the
    scenario), nothing subtracted. The roll axis is the body axis along LVLH x (along track) at the scenario's
    nadir attitude (`attitude.euler_lvlh_deg` / `q_body_to_lvlh`): body x when body = LVLH, body y for the
    [WHEELS] body axes (q_body_to_lvlh [0.5, -0.5, -0.5, -0.5]); --roll-axis x|y|z overrides it;
  - for two-wheel cases, the geometric magnetorquer share of a roll torque |<a^a, e_r>|, a^a = a_p x a_q / |.|
    for the surviving wheels p, q of the GE pyramid, and the achievable roll acceleration
    l^m |B| sqrt(1 - <b, a^a>^2) / (J_r |<a^a, e_r>|), J_r = e_r^T J e_r, averaged over the slew samples (B in
    body from EnvironmentSample.b_eci_T and SatelliteState.q_body_to_eci), both on the attitude actually flown
    and on the nominal case's attitude (the planned one).
Outputs: DIR/table.md, DIR/table.csv, DIR/summary.json, DIR/pointing_errors.png, DIR/roll_rate.png and
DIR/wheel_momenta_<case>.png for nominal, fail-1-3 and fail-1-2 (when run).

Only the Python standard library, numpy and matplotlib (Agg backend) are used; PyYAML is used when present to
read the scenario parameters, else a small line parser does.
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

ALL_CASES = ["nominal", "fail-1", "fail-2", "fail-3", "fail-4",
             "fail-1-2", "fail-1-3", "fail-1-4", "fail-2-3", "fail-2-4", "fail-3-4"]
MOMENTA_CASES = ["nominal", "fail-1-3", "fail-1-2"]
TOPICS = "cs/adcs_telemetry,cs/satellite_state,cs/environment_sample"
FOLLOW_LIMIT_DEG = 0.1
DPI = 110


# ----------------------------------------------------------------------------------------------------------------
# Scenario text and parameters
# ----------------------------------------------------------------------------------------------------------------
def failed_wheels(case):
    return [] if case == "nominal" else [int(x) for x in case.split("-")[1:]]


def strip_failures(text):
    """The scenario text without its top-level `failures:` block (the key line and every following line that is
    indented, a top-level list item, blank or a comment, up to the next top-level key)."""
    out, skipping = [], False
    for line in text.splitlines():
        if re.match(r"^failures\s*:", line):
            skipping = True
            continue
        if skipping:
            if line.strip() == "" or line.startswith((" ", "\t", "-", "#")):
                continue
            skipping = False
        out.append(line)
    return "\n".join(out).rstrip("\n") + "\n"


def case_scenario(text, case, at_s, mode, sat_id):
    base = strip_failures(text)
    wheels = failed_wheels(case)
    if not wheels:
        return base
    lines = ["", f"# Added by tools/sweep/wheel_failure_sweep.py: case {case}", "failures:"]
    for w in wheels:
        lines.append(f"  - {{at_s: {at_s:g}, satellite: {sat_id}, wheel: {w}, mode: {mode}}}")
    return base + "\n".join(lines) + "\n"


def _num(s):
    return float(str(s).strip())


def scenario_params(text, sat_wanted=None):
    """Parameters the analysis needs, from the scenario (PyYAML if available, else line matching)."""
    p = {}
    try:
        import yaml  # Debian python3-yaml; optional
        doc = yaml.safe_load(text)
        sats = doc.get("satellites", [])
        sat = next((s for s in sats if sat_wanted is None or str(s.get("id")) == sat_wanted), None)
        if sat is None:
            raise SystemExit(f"error: satellite {sat_wanted!r} not in the scenario")
        p["sat_id"] = str(sat["id"])
        p["step_s"] = float(doc.get("step_s", 1))
        p["duration_s"] = float(doc.get("duration_s", 0))
        wh = sat.get("wheels", {}) or {}
        p["layout"] = str(wh.get("layout", "ge-pyramid"))
        p["gamma_deg"] = float(wh.get("gamma_deg", 72))
        p["h_max_Nms"] = float(wh.get("max_momentum_Nms", 10))
        p["l_max_Am2"] = float((sat.get("magnetorquers", {}) or {}).get("max_dipole_Am2", 200))
        inertia = sat.get("inertia_kg_m2", [38, 47, 51])
        p["inertia_kg_m2"] = (np.array(inertia, dtype=float) if isinstance(inertia[0], list)
                              else np.diag(np.array(inertia, dtype=float))).tolist()
        att = sat.get("attitude", {}) or {}
        if "q_body_to_lvlh" in att:
            p["attitude"] = ("q_body_to_lvlh", [float(x) for x in att["q_body_to_lvlh"]])
        else:
            p["attitude"] = ("euler_lvlh_deg", [float(x) for x in att.get("euler_lvlh_deg", [0, 0, 0])])
        adcs = sat.get("adcs", {}) or {}
        p["T_u_s"] = float(adcs.get("period_s", 2))
        g = adcs.get("guidance", {}) or {}
        p["eps_max_deg_s2"] = float(g.get("max_accel_deg_s2", float("nan")))
        p["omega_max_deg_s"] = float(g.get("max_rate_deg_s", float("nan")))
        return p
    except ImportError:
        pass
    clean = "\n".join(line.split("#", 1)[0] for line in text.splitlines())

    def find(pattern, default, after=None):
        start = 0
        if after:
            m = re.search(after, clean, re.M)
            start = m.end() if m else 0
        m = re.compile(pattern, re.M).search(clean, start)
        return m.group(1) if m else default

    ids = re.findall(r"^\s*-\s*id\s*:\s*([\w.-]+)", clean, re.M)
    if sat_wanted and sat_wanted not in ids:
        raise SystemExit(f"error: satellite {sat_wanted!r} not in the scenario")
    p["sat_id"] = sat_wanted or (ids[0] if ids else "survey")
    p["step_s"] = _num(find(r"^step_s\s*:\s*(\S+)", 1))
    p["duration_s"] = _num(find(r"^duration_s\s*:\s*(\S+)", 0))
    p["layout"] = find(r"^\s+layout\s*:\s*([\w-]+)", "ge-pyramid")
    p["gamma_deg"] = _num(find(r"^\s+gamma_deg\s*:\s*(\S+)", 72))
    p["h_max_Nms"] = _num(find(r"^\s+max_momentum_Nms\s*:\s*(\S+)", 10))
    p["l_max_Am2"] = _num(find(r"max_dipole_Am2\s*:\s*([^\s,}]+)", 200))
    inertia = find(r"^\s+inertia_kg_m2\s*:\s*(\[[^#\n]*\])", "[38, 47, 51]")
    nums = [float(x) for x in re.findall(r"[-+0-9.eE]+", inertia)]
    p["inertia_kg_m2"] = (np.array(nums).reshape(3, 3) if len(nums) == 9 else np.diag(nums[:3])).tolist()
    q = find(r"^\s+q_body_to_lvlh\s*:\s*\[([^\]]+)\]", None)
    if q is not None:
        p["attitude"] = ("q_body_to_lvlh", [_num(x) for x in q.split(",")])
    else:
        e = find(r"^\s+euler_lvlh_deg\s*:\s*\[([^\]]+)\]", "0, 0, 0", after=r"^\s+attitude\s*:")
        p["attitude"] = ("euler_lvlh_deg", [_num(x) for x in e.split(",")])
    p["T_u_s"] = _num(find(r"^\s+period_s\s*:\s*(\S+)", 2, after=r"^\s+adcs\s*:\s*$"))
    p["eps_max_deg_s2"] = _num(find(r"max_accel_deg_s2\s*:\s*([^\s,}]+)", "nan"))
    p["omega_max_deg_s"] = _num(find(r"max_rate_deg_s\s*:\s*([^\s,}]+)", "nan"))
    return p


def ge_axes(gamma_deg):
    """GE pyramid axes in body (columns a1..a4), as WheelCluster::ge_pyramid builds them."""
    g = math.radians(gamma_deg)
    s, c = math.sin(g) / math.sqrt(2.0), math.cos(g)
    return np.array([[s, s, c], [-s, -s, c], [-s, s, c], [s, -s, c]]).T


def quat_matrix(q):
    """Rotation matrix of the quaternion (w, x, y, z): v' = q v q*."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def body_to_lvlh(attitude):
    kind, v = attitude
    if kind == "q_body_to_lvlh":
        return quat_matrix(v)
    roll, pitch, yaw = np.radians(v)          # 3-2-1: R = Rz(yaw) Ry(pitch) Rx(roll), body -> LVLH
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_name(e):
    k = int(np.argmax(np.abs(e)))
    if abs(abs(e[k]) - 1) < 1e-6:
        return f"body {'+' if e[k] > 0 else '-'}{'xyz'[k]}"
    return "body (" + ", ".join(f"{x:.3f}" for x in e) + ")"


def set_roll_axis(params, choice):
    """params['roll_axis_body'] (unit vector), its name and J_r = e_r^T J e_r."""
    if choice in ("x", "y", "z"):
        e = np.eye(3)["xyz".index(choice)]
        how = f"--roll-axis {choice}"
    else:
        e = body_to_lvlh(params["attitude"]).T @ np.array([1.0, 0, 0])    # LVLH x (along track) in body
        e[np.abs(e) < 1e-12] = 0.0
        how = f"LVLH x in body at the scenario's attitude ({params['attitude'][0]} {params['attitude'][1]})"
    params["roll_axis_body"] = e.tolist()
    params["roll_axis_name"] = axis_name(e)
    params["roll_axis_from"] = how
    params["J_roll_kg_m2"] = float(e @ np.array(params["inertia_kg_m2"]) @ e)


def auxiliary_axis(case, gamma_deg):
    """a^a = a_p x a_q / |a_p x a_q| for the surviving wheels p < q of a two-wheel case, else None."""
    failed = failed_wheels(case)
    if len(failed) != 2:
        return None, None
    p, q = [w for w in (1, 2, 3, 4) if w not in failed]
    a = ge_axes(gamma_deg)
    x = np.cross(a[:, p - 1], a[:, q - 1])
    return x / np.linalg.norm(x), (p, q)


# ----------------------------------------------------------------------------------------------------------------
# Reading the exported CSV tables
# ----------------------------------------------------------------------------------------------------------------
def read_table(path, sat_id):
    """{column name without unit: list of cells} for the rows of sat_id, ordered by step (last row of a step wins)."""
    with open(path, newline="") as f:
        rd = csv.reader(f)
        header = next(rd)
        names = [h.split(" (", 1)[0] for h in header]
        rows = [r for r in rd if len(r) > 1]
    if "sat_id" in names:
        k = names.index("sat_id")
        rows = [r for r in rows if r[k] == sat_id]
    ks = names.index("step")
    by_step = {}
    for r in rows:
        by_step[int(r[ks])] = r
    steps = sorted(by_step)
    cols = {n: [] for n in names}
    for s in steps:
        r = by_step[s]
        for j, n in enumerate(names):
            cols[n].append(r[j] if j < len(r) else "")
    return cols


def fcol(cols, name):
    return np.array([float(c) if c not in ("", "nan") else np.nan for c in cols[name]], dtype=float)


def vec(cols, base, n):
    return np.column_stack([fcol(cols, f"{base}[{i}]") for i in range(n)])


def rot_body_to_eci(q):
    """(N,4) quaternions (w, x, y, z) rotating body vectors into ECI -> (N,3,3) matrices."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    r = np.empty((len(q), 3, 3))
    r[:, 0, 0] = 1 - 2 * (y * y + z * z)
    r[:, 0, 1] = 2 * (x * y - w * z)
    r[:, 0, 2] = 2 * (x * z + w * y)
    r[:, 1, 0] = 2 * (x * y + w * z)
    r[:, 1, 1] = 1 - 2 * (x * x + z * z)
    r[:, 1, 2] = 2 * (y * z - w * x)
    r[:, 2, 0] = 2 * (x * z - w * y)
    r[:, 2, 1] = 2 * (y * z + w * x)
    r[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return r


def load_case(csv_dir, sat_id):
    tel = read_table(os.path.join(csv_dir, "cs_adcs_telemetry.csv"), sat_id)
    st = read_table(os.path.join(csv_dir, "cs_satellite_state.csv"), sat_id)
    env = read_table(os.path.join(csv_dir, "cs_environment_sample.csv"), sat_id)
    d = {}
    step = np.array([int(s) for s in tel["step"]])
    d["step"] = step
    d["t"] = fcol(tel, "t_s")
    d["dphi"] = vec(tel, "attitude_error_rad", 3)
    d["domega"] = vec(tel, "rate_error_rad_s", 3)
    nw = sum(1 for n in tel if n.startswith("wheel_momentum_Nms["))
    d["h"] = vec(tel, "wheel_momentum_Nms", nw)
    d["dipole"] = vec(tel, "dipole_Am2", 3)
    d["mode"] = np.array(tel["mode"], dtype=object)
    d["phase"] = np.array(tel["guidance_phase"], dtype=object)
    na = sum(1 for n in tel if n.startswith("active_wheels["))
    d["active"] = [tuple(int(tel[f"active_wheels[{i}]"][k]) for i in range(na)
                         if tel[f"active_wheels[{i}]"][k] != "") for k in range(len(step))]
    # SatelliteState and EnvironmentSample on the telemetry's steps (NaN where a step is missing).
    def on_steps(cols, fn):
        s = np.array([int(x) for x in cols["step"]])
        val = fn(cols)
        out = np.full((len(step),) + val.shape[1:], np.nan)
        pos = {v: i for i, v in enumerate(s)}
        for k, v in enumerate(step):
            if v in pos:
                out[k] = val[pos[v]]
        return out
    d["omega"] = on_steps(st, lambda c: vec(c, "omega_body_rad_s", 3))
    d["q"] = on_steps(st, lambda c: vec(c, "q_body_to_eci", 4))
    d["b_eci"] = on_steps(env, lambda c: vec(c, "b_eci_T", 3))
    return d


# ----------------------------------------------------------------------------------------------------------------
# Analysis
# ----------------------------------------------------------------------------------------------------------------
def runs_of(t, phase, pred):
    out, k, n = [], 0, len(t)
    while k < n:
        if pred(phase[k]):
            j = k
            while j + 1 < n and phase[j + 1] == phase[k]:
                j += 1
            out.append((float(t[k]), float(t[j]), str(phase[k])))
            k = j + 1
        else:
            k += 1
    return out


def is_route(ph):
    return str(ph).startswith("segment")


def is_slew(ph):
    return str(ph).startswith("slew")


def roll_accel(t, omega_x, window):
    """Finite differences of omega_x (the rate about the roll axis) over `window` samples: (t_mid, α, index of
    the window's middle sample)."""
    w = max(1, int(window))
    if len(t) <= w:
        return np.array([]), np.array([]), np.array([], dtype=int)
    a = (omega_x[w:] - omega_x[:-w]) / (t[w:] - t[:-w])
    mid = np.arange(len(a)) + w // 2
    return t[mid], a, mid


def achievable_accel(d, aa, params, mask):
    """Mean over mask of l^m |B| sqrt(1 - <b, a^a>^2) / (J_r |<a^a, e_r>|) in deg/s² (inf when the share is 0)."""
    share = abs(float(aa @ np.array(params["roll_axis_body"])))
    if share < 1e-12:
        return float("inf")
    ok = mask & np.all(np.isfinite(d["q"]), axis=1) & np.all(np.isfinite(d["b_eci"]), axis=1)
    if not ok.any():
        return float("nan")
    r = rot_body_to_eci(d["q"][ok])
    b_body = np.einsum("nji,nj->ni", r, d["b_eci"][ok])       # Rᵀ b_eci
    bn = np.linalg.norm(b_body, axis=1)
    cosang = (b_body @ aa) / bn
    acc = params["l_max_Am2"] * bn * np.sqrt(np.clip(1 - cosang ** 2, 0, 1)) / (params["J_roll_kg_m2"] * share)
    return math.degrees(float(np.mean(acc)))


def analyse(case, d, params, at_s, nominal=None):
    deg = math.degrees
    t, phase = d["t"], d["phase"]
    route = np.array([is_route(p) for p in phase])
    slew = np.array([is_slew(p) for p in phase])
    dphi_deg = np.degrees(d["dphi"])
    dom_deg = np.degrees(d["domega"])
    err = np.linalg.norm(dphi_deg, axis=1)
    res = {"case": case, "failed_wheels": failed_wheels(case), "route_samples": int(route.sum()),
           "slew_samples": int(slew.sum())}
    if route.any():
        res["dphi_mean_deg"] = dphi_deg[route].mean(axis=0).tolist()
        res["dphi_std_deg"] = dphi_deg[route].std(axis=0).tolist()
        res["dphi_abs_mean_deg"] = np.abs(dphi_deg[route]).mean(axis=0).tolist()
        res["domega_mean_deg_s"] = dom_deg[route].mean(axis=0).tolist()
        res["domega_std_deg_s"] = dom_deg[route].std(axis=0).tolist()
        res["dphi_norm_mean_deg"] = float(err[route].mean())
        res["dphi_norm_peak_deg"] = float(err[route].max())
        per_seg = {}
        for t0, t1, name in runs_of(t, phase, is_route):
            m = (t >= t0) & (t <= t1)
            per_seg[name] = {"t0_s": t0, "t1_s": t1, "peak_deg": float(err[m].max()),
                             "mean_deg": float(err[m].mean())}
        res["per_route"] = per_seg
        res["followed"] = bool(res["dphi_norm_peak_deg"] < FOLLOW_LIMIT_DEG)
    else:
        res["followed"] = None
    # Whole-run peak and where it happened (tumbling shows here).
    k = int(np.nanargmax(err))
    res["run_peak_dphi_deg"] = float(err[k])
    res["run_peak_at_s"] = float(t[k])
    res["run_peak_phase"] = str(phase[k])
    # Mode after the failure (nominal: over the run).
    after = t > at_s if failed_wheels(case) else np.ones_like(t, dtype=bool)
    modes = []
    for m in d["mode"][after]:
        if not modes or modes[-1] != m:
            modes.append(str(m))
    res["modes_after_failure"] = modes
    res["mode"] = " → ".join(modes) if modes else "?"
    act = [a for a, ok in zip(d["active"], after) if ok]
    res["active_wheels_at_end"] = list(act[-1]) if act else []
    # Realised roll acceleration during the slews (first differences over T_u, nothing subtracted), and the
    # reference's (ω - δω) for comparison.
    window = max(1, round(params["T_u_s"] / params["step_s"]))
    er = np.array(params["roll_axis_body"])
    w_roll = d["omega"] @ er
    ref_roll = (d["omega"] - d["domega"]) @ er
    _, a, mid = roll_accel(t, w_roll, window)
    _, a_ref, _ = roll_accel(t, ref_roll, window)
    sel = slew[mid] if len(mid) else np.array([], dtype=bool)
    res["realised_peak_roll_accel_deg_s2"] = float(deg(np.nanmax(np.abs(a[sel])))) if sel.any() else None
    res["reference_peak_roll_accel_deg_s2"] = float(deg(np.nanmax(np.abs(a_ref[sel])))) if sel.any() else None
    res["peak_roll_rate_deg_s"] = float(deg(np.nanmax(np.abs(w_roll))))
    res["reference_peak_roll_rate_deg_s"] = float(deg(np.nanmax(np.abs(ref_roll))))
    # Magnetorquer share of a roll torque and the achievable roll acceleration (two-wheel cases).
    aa, pair = auxiliary_axis(case, params["gamma_deg"])
    if aa is not None:
        res["surviving_wheels"] = list(pair)
        res["aux_axis_body"] = aa.tolist()
        res["mtq_roll_share"] = abs(float(aa @ er))
        res["achievable_roll_accel_deg_s2"] = achievable_accel(d, aa, params, slew)
        if nominal is not None:
            nslew = np.array([is_slew(p) for p in nominal["phase"]])
            res["achievable_roll_accel_planned_deg_s2"] = achievable_accel(nominal, aa, params, nslew)
    else:
        res["mtq_roll_share"] = None
        res["achievable_roll_accel_deg_s2"] = None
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
    def __init__(self, exe, timeout, retries):
        self.exe, self.timeout, self.retries = exe, timeout, retries
        self.retried = []
        self.loader = None
        self.loaded = {}
        self.lock = threading.Lock()
        self.procs = set()
        self.stop = threading.Event()
        self.done = 0
        self.total = 0

    def _call(self, argv, log_path):
        with open(log_path, "ab") as log:
            log.write(("$ " + " ".join(argv) + "\n").encode())
            log.flush()
            p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
            with self.lock:
                self.procs.add(p)
            try:
                rc = p.wait(timeout=self.timeout)
            except subprocess.TimeoutExpired:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
                rc = f"timeout after {self.timeout:g} s"
            finally:
                with self.lock:
                    self.procs.discard(p)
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

    def run_case(self, case, case_dir, domain):
        """Run + export one case; returns (case, ok, message, timings). A failure stops the starting of cases."""
        res = self._run_case(case, case_dir, domain)
        if res[1] is False:
            self.stop.set()
            say(f"  FAILED  {case:<9} {res[2]}")
        return res

    def _run_case(self, case, case_dir, domain):
        if self.stop.is_set():
            return case, None, "not started", {}
        log = os.path.join(case_dir, "run.log")
        scen = os.path.join(case_dir, "scenario.yaml")
        say(f"  start   {case:<9} domain {domain}")
        t0 = time.monotonic()
        attempts = 0
        while True:
            attempts += 1
            rc = self._call([self.exe, "run", scen, "--out", case_dir, "--domain", str(domain), "--quiet"], log)
            # A run that hangs (seen once: stuck at t = 0 after "all processes ready") is stopped by the timeout
            # and, up to --retries times, started again; any other failure is final.
            if not (isinstance(rc, str) and rc.startswith("timeout")) or attempts > self.retries or \
                    self.stop.is_set():
                break
            say(f"  retry   {case:<9} ({rc}; attempt {attempts + 1})")
            self.retried.append(case)
            for stale in ("recording.mcap", "summary.json"):
                if os.path.exists(os.path.join(case_dir, stale)):
                    os.remove(os.path.join(case_dir, stale))
        t_run = time.monotonic() - t0
        rec = os.path.join(case_dir, "recording.mcap")
        if rc != 0 or not os.path.exists(os.path.join(case_dir, "summary.json")) or not os.path.exists(rec):
            why = f"exit status {rc}" if rc != 0 else "no summary.json/recording.mcap"
            return case, False, f"constellation run failed ({why})", {"run_s": t_run, "attempts": attempts}
        t1 = time.monotonic()
        rc = self._call([self.exe, "export", rec, "--csv", os.path.join(case_dir, "csv"), "--topics", TOPICS], log)
        t_exp = time.monotonic() - t1
        if rc != 0:
            return case, False, f"constellation export failed (exit status {rc})", {"run_s": t_run, "export_s": t_exp}
        with self.lock:
            self.done += 1
            n = self.done
        say(f"  [{n:2d}/{self.total}] {case:<9} done: run {t_run:5.1f} s, export {t_exp:4.1f} s")
        tm = {"run_s": t_run, "export_s": t_exp, "attempts": attempts}
        if self.loader is not None:     # read the tables while the other runs go on
            try:
                self.loaded[case] = self.loader(os.path.join(case_dir, "csv"))
            except Exception as e:  # noqa: BLE001 - reported with the case name
                return case, False, f"reading the exported CSV failed: {e!r}", tm
        return case, True, "ok", tm


def json_safe(x):
    """Strict JSON: inf -> "inf" (the wheels alone span the roll axis), nan -> null."""
    if isinstance(x, float):
        return None if math.isnan(x) else ("inf" if math.isinf(x) else x)
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return x


def tail(path, n=40):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-n:])
    except OSError as e:
        return f"(no log: {e})"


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


# ----------------------------------------------------------------------------------------------------------------
# Output
# ----------------------------------------------------------------------------------------------------------------
def fmt(x, spec=".2e"):
    if x is None:
        return "—"
    if isinstance(x, float) and math.isinf(x):
        return "∞ (wheels)"
    if isinstance(x, float) and math.isnan(x):
        return "nan"
    return format(x, spec)


def write_tables(out, results, params, args, scenario_path):
    ms = lambda r, k, i: (f"{fmt(r[k + '_mean' + ('_deg' if k == 'dphi' else '_deg_s')][i])} / "
                          f"{fmt(r[k + '_std' + ('_deg' if k == 'dphi' else '_deg_s')][i])}") \
        if r.get(k + "_mean" + ("_deg" if k == "dphi" else "_deg_s")) else "—"
    fail_txt = (f"wheels failed `{args.mode}` at t = {args.at:g} s" if any(failed_wheels(r['case']) for r in results)
                else "no failure")
    eps = params.get("eps_max_deg_s2")
    lines = [
        f"### Wheel-failure sweep: `{os.path.relpath(scenario_path)}`",
        "",
        f"Scenario `{os.path.basename(scenario_path)}` (satellite `{params['sat_id']}`, {params['layout']} γ = "
        f"{params['gamma_deg']:g}°, guidance ε^m = {eps:g} °/s², ω^m = {params['omega_max_deg_s']:g} °/s); "
        f"{fail_txt} (case `fail-p[-q]` = wheels p[, q] {args.mode}).",
        "",
        "- Statistics over the samples whose guidance phase starts with `segment` (the scanning routes, every "
        f"{params['step_s']:g} s step): signed δφ, δω per body axis (AdcsTelemetry, body frame), mean / σ "
        "(population σ).",
        f"- **followed** = peak |δφ| over the routes < {FOLLOW_LIMIT_DEG:g}° (|δφ| = norm of the attitude-error "
        "rotation vector); **peak per route** = the same peak for each route in turn.",
        "- **mode** = ADCS mode(s) after the failure (whole run for nominal).",
        f"- Roll axis e_r = **{params['roll_axis_name']}** ({params['roll_axis_from']}).",
        "- **MTQ roll share** = |⟨a^a, e_r⟩|, a^a = a_p × a_q / |a_p × a_q| for the surviving wheels p, q (two-wheel "
        "cases only).",
        f"- **achievable roll accel** = mean over the slew samples of l^m |B| √(1 − ⟨b, a^a⟩²) / (J_r |⟨a^a, e_r⟩|), "
        f"l^m = {params['l_max_Am2']:g} A·m², J_r = {params['J_roll_kg_m2']:g} kg·m², B in body from the attitude "
        "flown; in brackets, the same on the nominal run's (planned) attitude. ∞ = the two wheels span the roll "
        "axis.",
        f"- **realised peak roll accel** = max |Δ⟨ω, e_r⟩/Δt| of SatelliteState.omega_body_rad_s over T_u = "
        f"{params['T_u_s']:g} s during the slew phases (guidance phase `slew`), nothing subtracted; the "
        f"reference's own peak is {{ref_acc}} °/s².",
        "",
        "| case | δφx (°) mean / σ | δφy (°) mean / σ | δφz (°) mean / σ | δωx (°/s) mean / σ | δωy (°/s) mean / σ "
        "| δωz (°/s) mean / σ | mean \\|δφ\\| (°) | peak \\|δφ\\| (°) | peak per route (°) | followed? | mode "
        "| MTQ roll share "
        "| achievable roll accel (°/s²) | realised peak roll accel (°/s²) |",
        "|---|" + "---:|" * 9 + ":---:|---|" + "---:|" * 3,
    ]
    for r in results:
        ach = fmt(r.get("achievable_roll_accel_deg_s2"), ".2g")
        if r.get("achievable_roll_accel_planned_deg_s2") is not None and \
                not math.isinf(r["achievable_roll_accel_planned_deg_s2"]):
            ach += f" ({fmt(r['achievable_roll_accel_planned_deg_s2'], '.2g')})"
        followed = {True: "yes", False: "**no**", None: "—"}[r["followed"]]
        cells = [r["case"]] + [ms(r, "dphi", i) for i in range(3)] + [ms(r, "domega", i) for i in range(3)] + [
            fmt(r.get("dphi_norm_mean_deg")), fmt(r.get("dphi_norm_peak_deg")),
            " / ".join(fmt(v["peak_deg"], ".2g") for v in r.get("per_route", {}).values()) or "—", followed, r["mode"],
            fmt(r.get("mtq_roll_share"), ".3f"), ach, fmt(r.get("realised_peak_roll_accel_deg_s2"), "#.3g")]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    refs = [r["reference_peak_roll_accel_deg_s2"] for r in results if r.get("reference_peak_roll_accel_deg_s2")]
    ref_acc = f"{max(refs):#.3g}" if refs else "—"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(lines).replace("{ref_acc}", ref_acc))

    cols = ["case", "failed_wheels"]
    for k, u in (("dphi", "deg"), ("domega", "deg_s")):
        for stat in ("mean", "std"):
            cols += [f"{k}_{stat}_{a}_{u}" for a in "xyz"]
    cols += [f"dphi_abs_mean_{a}_deg" for a in "xyz"]
    cols += ["dphi_norm_mean_deg", "dphi_norm_peak_deg", "followed", "mode", "mtq_roll_share",
             "achievable_roll_accel_deg_s2", "achievable_roll_accel_planned_deg_s2",
             "realised_peak_roll_accel_deg_s2", "reference_peak_roll_accel_deg_s2", "run_peak_dphi_deg",
             "run_peak_at_s", "run_peak_phase"]
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in results:
            row = [r["case"], " ".join(map(str, r["failed_wheels"]))]
            for k, u in (("dphi", "deg"), ("domega", "deg_s")):
                for stat in ("mean", "std"):
                    v = r.get(f"{k}_{stat}_{u}")
                    row += [repr(x) for x in v] if v else ["", "", ""]
            v = r.get("dphi_abs_mean_deg")
            row += [repr(x) for x in v] if v else ["", "", ""]
            for c in cols[len(row):]:
                x = r.get(c)
                row.append("" if x is None else (repr(x) if isinstance(x, float) else str(x)))
            w.writerow(row)


def shade_routes(ax, routes):
    for i, (t0, t1, _) in enumerate(routes):
        ax.axvspan(t0, t1, color="0.85", zorder=0, label="routes" if i == 0 else None)


def case_style(case):
    colors = {"nominal": "black", "fail-1": "#1f77b4", "fail-2": "#4a90c8", "fail-3": "#6fa8dc", "fail-4": "#9cc3e8",
              "fail-1-2": "#d62728", "fail-3-4": "#ff7f0e", "fail-1-3": "#2ca02c", "fail-1-4": "#17becf",
              "fail-2-3": "#9467bd", "fail-2-4": "#8c564b"}
    n = len(failed_wheels(case))
    ls = "-" if n != 1 else ":"
    lw = 1.6 if n == 2 and case in ("fail-1-2", "fail-3-4") else 1.0
    return dict(color=colors.get(case, None), ls=ls, lw=lw)


def plot_pointing(out, data, routes, at_s, title):
    fig, ax = plt.subplots(figsize=(12, 6))
    shade_routes(ax, routes)
    for case, d in data.items():
        e = np.linalg.norm(np.degrees(d["dphi"]), axis=1)
        ax.semilogy(d["t"], np.maximum(e, 1e-9), label=case, **case_style(case))
    ax.axhline(FOLLOW_LIMIT_DEG, color="red", lw=0.8, ls="--", label=f"{FOLLOW_LIMIT_DEG:g}° criterion")
    if any(failed_wheels(c) for c in data):
        ax.axvline(at_s, color="k", lw=0.8, ls="-.", label=f"failure t = {at_s:g} s")
    ax.set_ylim(1e-9, 300)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|δφ| (deg, log)")
    ax.set_title(title)
    ax.grid(True, which="major", alpha=0.4)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "pointing_errors.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_roll_rate(out, data, routes, at_s, title, params):
    cases = list(data)
    nom = data.get("nominal", data[cases[0]])
    slews = runs_of(nom["t"], nom["phase"], is_slew)
    # Zoom on the longest slew (the one between the routes).
    zoom = max(slews, key=lambda s: s[1] - s[0]) if slews else None
    ncol = 2 if zoom else 1
    fig, axes = plt.subplots(len(cases), ncol, figsize=(12, 1.55 * len(cases) + 1.0), squeeze=False,
                             sharex="col")
    for i, case in enumerate(cases):
        d = data[case]
        er = np.array(params["roll_axis_body"])
        w = np.degrees(d["omega"] @ er)
        ref = np.degrees((d["omega"] - d["domega"]) @ er)
        for j in range(ncol):
            ax = axes[i, j]
            shade_routes(ax, routes)
            for t0, t1, _ in slews:
                ax.axvspan(t0, t1, color="#fde0b0", zorder=0)
            ax.plot(d["t"], ref, color="0.3", ls="--", lw=1.0, label="reference ⟨ω − δω, e_r⟩")
            ax.plot(d["t"], w, lw=1.0, label="body ⟨ω, e_r⟩", color=case_style(case)["color"])
            if failed_wheels(case):
                ax.axvline(at_s, color="k", lw=0.7, ls="-.")
            ax.grid(True, alpha=0.4)
            ax.tick_params(labelsize=8)
            if j == 0:
                ax.set_ylabel(case, fontsize=9)
            if j == 1:
                pad = 0.6 * (zoom[1] - zoom[0]) + 5
                ax.set_xlim(zoom[0] - pad, zoom[1] + pad)
                m = (d["t"] >= zoom[0] - pad) & (d["t"] <= zoom[1] + pad)
                lim = 1.15 * max(np.nanmax(np.abs(ref[m])), np.nanmax(np.abs(w[m])), 1e-3)
                ax.set_ylim(-lim, lim)
    axes[0, 0].set_title(f"roll rate about e_r = {params['roll_axis_name']} (deg/s) — whole run "
                         "(orange = slews, grey = routes)", fontsize=10)
    if zoom:
        axes[0, 1].set_title(f"zoom on the slew {zoom[0]:g}–{zoom[1]:g} s", fontsize=10)
    axes[0, -1].legend(loc="upper right", fontsize=8)
    for j in range(ncol):
        axes[-1, j].set_xlabel("t (s)")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.985))
    path = os.path.join(out, "roll_rate.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_momenta(out, case, d, routes, at_s, params, title):
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(12, 7), sharex=True)
    for ax in (ax1, ax2):
        shade_routes(ax, routes)
        if failed_wheels(case):
            ax.axvline(at_s, color="k", lw=0.8, ls="-.", label=f"failure t = {at_s:g} s")
        ax.grid(True, alpha=0.4)
    for p in range(d["h"].shape[1]):
        lab = f"h{p + 1}" + (" (failed)" if (p + 1) in failed_wheels(case) else "")
        ax1.plot(d["t"], d["h"][:, p], lw=1.1, label=lab, ls=":" if (p + 1) in failed_wheels(case) else "-")
    hm = params["h_max_Nms"]
    ax1.axhline(hm, color="red", lw=0.8, ls="--", label=f"±h^m = {hm:g} N·m·s")
    ax1.axhline(-hm, color="red", lw=0.8, ls="--")
    lim = 1.1 * max(np.nanmax(np.abs(d["h"])), 1e-3)
    ax1.set_ylim(-min(lim, 1.2 * hm), min(lim, 1.2 * hm))
    ax1.set_ylabel("wheel momentum h_p (N·m·s)")
    ax1.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    for i, a in enumerate("xyz"):
        ax2.plot(d["t"], d["dipole"][:, i], lw=0.9, label=f"L_{a}")
    lm = params["l_max_Am2"]
    ax2.axhline(lm, color="red", lw=0.8, ls="--", label=f"±l^m = {lm:g} A·m²")
    ax2.axhline(-lm, color="red", lw=0.8, ls="--")
    ax2.set_ylabel("magnetorquer dipole (A·m², body)")
    ax2.set_xlabel("t (s)")
    ax2.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    ax1.set_title(f"{title} — {case}")
    fig.tight_layout()
    path = os.path.join(out, f"wheel_momenta_{case}.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------------------------------------------
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", help="wheel scenario YAML (e.g. scenarios/wheels-survey-600km.yaml)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    ap.add_argument("--at", type=float, default=300.0, help="failure time, s (default 300)")
    ap.add_argument("--mode", choices=["off", "stuck"], default="off", help="failure mode (default off)")
    ap.add_argument("--domain-base", type=int, default=100, help="DDS domain of case i is BASE + i (default 100)")
    ap.add_argument("--constellation", help="constellation executable (default: on PATH, else build/release/bin)")
    ap.add_argument("--cases", help="comma list of cases to run (default all 11: " + ",".join(ALL_CASES) + ")")
    ap.add_argument("--roll-axis", choices=["auto", "x", "y", "z"], default="auto",
                    help="body roll axis (default auto: the body axis along LVLH x at the scenario's attitude)")
    ap.add_argument("--satellite", help="satellite id the failures apply to (default: the first satellite)")
    ap.add_argument("--timeout", type=float, default=120.0,
                    help="per constellation call, s (default 120; a run takes 2-8 s)")
    ap.add_argument("--retries", type=int, default=1, help="restarts of a run that timed out (default 1)")
    ap.add_argument("--analyse-only", action="store_true", help="skip the runs; analyse DIR/cases/* as they are")
    args = ap.parse_args(argv)

    cases = ALL_CASES if not args.cases else [c.strip() for c in args.cases.split(",") if c.strip()]
    bad = [c for c in cases if c not in ALL_CASES]
    if bad:
        ap.error(f"unknown case(s) {', '.join(bad)}; known: {', '.join(ALL_CASES)}")
    if args.jobs < 1:
        ap.error("--jobs must be >= 1")
    if args.domain_base < 0 or args.domain_base + len(ALL_CASES) - 1 > 232:
        ap.error("--domain-base must keep every domain in 0..232")
    with open(args.scenario) as f:
        text = f.read()
    params = scenario_params(text, args.satellite)
    set_roll_axis(params, args.roll_axis)
    if params["layout"] != "ge-pyramid":
        print(f"warning: layout {params['layout']!r}: the MTQ share uses the GE pyramid axes", file=sys.stderr)
    out = os.path.abspath(args.out)
    os.makedirs(os.path.join(out, "cases"), exist_ok=True)
    exe = find_constellation(args.constellation)
    t_start = time.monotonic()

    case_dirs = {c: os.path.join(out, "cases", c) for c in cases}
    timings = {}
    loaded = {}
    retried = []
    if not args.analyse_only:
        for c in cases:
            d = case_dirs[c]
            if os.path.isdir(d):
                shutil.rmtree(d)
            os.makedirs(d)
            with open(os.path.join(d, "scenario.yaml"), "w") as f:
                f.write(case_scenario(text, c, args.at, args.mode, params["sat_id"]))
        runner = Runner(exe, args.timeout, args.retries)
        runner.loader = lambda csv_dir: load_case(csv_dir, params["sat_id"])
        runner.total = len(cases)
        print(f"sweep: {len(cases)} case(s) of {args.scenario}, {args.jobs} at a time, failure {args.mode} at "
              f"t = {args.at:g} s, domains {args.domain_base}+i, {exe}", flush=True)
        failures = []
        pool = ThreadPoolExecutor(max_workers=args.jobs)
        futs = [pool.submit(runner.run_case, c, case_dirs[c], args.domain_base + ALL_CASES.index(c)) for c in cases]
        try:
            for fut in futs:
                case, ok, msg, tm = fut.result()
                timings[case] = tm
                if ok is False:
                    failures.append((case, msg))
                    runner.stop.set()   # start no further case; those running finish
        except KeyboardInterrupt:
            print("\ninterrupted: stopping the runs", file=sys.stderr)
            runner.interrupt()
            pool.shutdown(wait=True)
            return 130
        pool.shutdown(wait=True)
        if failures:
            for case, msg in failures:
                log = os.path.join(case_dirs[case], "run.log")
                print(f"\nerror: case {case}: {msg}; log {log}, its tail:\n{tail(log)}", file=sys.stderr)
            skipped = [c for c in cases if timings.get(c) == {}]
            if skipped:
                print(f"not run: {', '.join(skipped)}", file=sys.stderr)
            return 1
        loaded, retried = runner.loaded, runner.retried
    t_runs = time.monotonic() - t_start

    # Analysis.
    data = {}
    for c in cases:
        data[c] = loaded.get(c) or load_case(os.path.join(case_dirs[c], "csv"), params["sat_id"])
    nominal = data.get("nominal")
    results = [analyse(c, data[c], params, args.at, nominal) for c in cases]
    ref = nominal if nominal is not None else data[cases[0]]
    routes = runs_of(ref["t"], ref["phase"], is_route)
    # Cross-check of the roll axis: the reference rate during the slews should lie along it.
    sl = np.array([is_slew(p) for p in ref["phase"]])
    if sl.any():
        wref = (ref["omega"] - ref["domega"])[sl]
        wref = wref - np.nanmean((ref["omega"] - ref["domega"])[~sl], axis=0)   # remove the orbital rate
        big = wref[np.argmax(np.linalg.norm(wref, axis=1))]
        c = abs(big @ np.array(params["roll_axis_body"])) / max(np.linalg.norm(big), 1e-30)
        params["slew_rate_alignment_with_roll_axis"] = float(c)
        if c < 0.9:
            print(f"warning: the reference slew rate is not along the roll axis {params['roll_axis_name']} "
                  f"(|cos| = {c:.2f}); check --roll-axis", file=sys.stderr)
    write_tables(out, results, params, args, args.scenario)
    title = (f"{os.path.basename(args.scenario)}: wheels {args.mode} at t = {args.at:g} s "
             f"(ε^m = {params['eps_max_deg_s2']:g} °/s²)")
    figs = [plot_pointing(out, data, routes, args.at, title), plot_roll_rate(out, data, routes, args.at, title, params)]
    for c in MOMENTA_CASES:
        if c in data:
            figs.append(plot_momenta(out, c, data[c], routes, args.at, params, title))
    wall = time.monotonic() - t_start
    summary = {
        "scenario": os.path.abspath(args.scenario), "failure_at_s": args.at, "failure_mode": args.mode,
        "cases": cases, "jobs": args.jobs, "domain_base": args.domain_base, "constellation": exe,
        "parameters": params, "criteria": {
            "route_samples": "guidance_phase starts with 'segment'",
            "followed": f"peak |dphi| over the routes < {FOLLOW_LIMIT_DEG} deg",
            "std": "population (ddof = 0)",
            "realised_roll_accel": f"first differences of omega_body_rad_s . e_r over T_u = {params['T_u_s']} s, "
                                   "max |.| over the slew phases",
            "achievable_roll_accel": "mean over the slew samples of l^m |B| sqrt(1-<b,a^a>^2)/(J_r |<a^a,e_r>|); "
                                     "_planned: on the nominal run's attitude"},
        "routes": [{"t0_s": a, "t1_s": b, "phase": n} for a, b, n in routes],
        "slews": [{"t0_s": a, "t1_s": b} for a, b, _ in runs_of(ref["t"], ref["phase"], is_slew)],
        "wall_seconds": {"runs_and_exports": t_runs, "total": wall, "per_case": timings},
        "retried_after_timeout": retried,
        "results": results, "files": [os.path.basename(p) for p in figs] + ["table.md", "table.csv"],
    }
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(json_safe(summary), f, indent=2, allow_nan=False)
    for name in ["table.md", "table.csv", "summary.json"] + [os.path.basename(p) for p in figs]:
        print(f"wrote {os.path.join(out, name)}")
    if retried:
        print(f"note: restarted after a timeout: {', '.join(retried)}")
    print(f"wall time: {wall:.1f} s (runs + exports {t_runs:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
