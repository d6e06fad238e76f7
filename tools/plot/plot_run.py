#!/usr/bin/env python3
"""Turn the CSV tables exported from a run's recording into PNG figures and an index.html report.

Usage:  /usr/bin/python3 tools/plot/plot_run.py DATA_DIR --out OUT_DIR

DATA_DIR is what `constellation plot FILE` writes: run_info.json plus one CSV per topic (cs_satellite_state.csv,
cs_environment_sample.csv, ...). Only cs_satellite_state.csv is required; the figures of any other missing table
are left out. See tools/plot/README.md for what each figure answers.

Only the Python standard library, numpy and matplotlib (Agg backend) are used.
"""

import argparse
import csv
import html
import json
import math
import os
import sys
from operator import itemgetter

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.patches  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

# ----------------------------------------------------------------------------------------------------------------
# Constants and defaults (used only when neither run_info.json nor cs_environment_model.csv give them)
# ----------------------------------------------------------------------------------------------------------------
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
WGS84_B = WGS84_A * (1.0 - WGS84_F)
DEFAULT_MU = 3.986004418e14
DEFAULT_EARTH_ROTATION = 7.292115e-5

MAX_POINTS = 20000          # per plotted line; longer series are decimated
DPI = 110
CHUNK_ROWS = 100000         # CSV rows converted to numpy at a time (bounds memory for 10^6-row tables)
FAST_PATH_MIN_BYTES = 1 << 20   # tables at least this large are tried with np.loadtxt first
CONVERGED_R_M = 1.0         # the formation's convergence criterion: |e_r| < 1 m and |e_v| < 1 mm/s
CONVERGED_V_M_S = 1e-3


# ----------------------------------------------------------------------------------------------------------------
# Pure helpers (tested against closed forms in tests/plot/test_plot_run.py)
# ----------------------------------------------------------------------------------------------------------------
def _rows(a):
    """(3,) or (N,3) -> (N,3) float array, and whether the input was a single vector."""
    a = np.asarray(a, dtype=float)
    return (a.reshape(1, -1), True) if a.ndim == 1 else (a, False)


def _unit(a):
    return a / np.linalg.norm(a, axis=1, keepdims=True)


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def orbital_elements(r, v, mu):
    """Osculating Keplerian elements from ECI position r (m) and velocity v (m/s), (3,) or (N,3).

    Returns a dict of arrays (or floats for a single vector): a_m, e, i_rad, raan_rad, argp_rad, nu_rad, u_rad
    (argument of latitude). Angles in [0, 2π) except i in [0, π]. For an equatorial orbit the node is taken on
    +x (RAAN = 0); for a circular orbit argp = 0 and nu = u.
    """
    r, single = _rows(r)
    v, _ = _rows(v)
    rn = np.linalg.norm(r, axis=1)
    v2 = _dot(v, v)
    h = np.cross(r, v)
    hn = np.linalg.norm(h, axis=1)
    hu = h / hn[:, None]
    a = 1.0 / (2.0 / rn - v2 / mu)
    e_vec = ((v2 - mu / rn)[:, None] * r - _dot(r, v)[:, None] * v) / mu
    e = np.linalg.norm(e_vec, axis=1)
    i = np.arccos(np.clip(hu[:, 2], -1.0, 1.0))
    node = np.stack([-h[:, 1], h[:, 0], np.zeros_like(hn)], axis=1)
    nn = np.linalg.norm(node, axis=1)
    equatorial = nn < 1e-12 * hn
    node[equatorial] = [1.0, 0.0, 0.0]
    node = _unit(node)
    raan = np.arctan2(node[:, 1], node[:, 0])
    circular = e < 1e-13
    e_dir = np.where(circular[:, None], node, e_vec)
    argp = np.arctan2(_dot(hu, np.cross(node, e_dir)), _dot(node, e_dir))
    argp = np.where(circular, 0.0, argp)
    nu = np.arctan2(_dot(hu, np.cross(e_dir, r)), _dot(e_dir, r))
    u = np.arctan2(_dot(hu, np.cross(node, r)), _dot(node, r))
    two_pi = 2.0 * np.pi
    out = {"a_m": a, "e": e, "i_rad": i, "raan_rad": np.mod(raan, two_pi), "argp_rad": np.mod(argp, two_pi),
           "nu_rad": np.mod(nu, two_pi), "u_rad": np.mod(u, two_pi)}
    if single:
        out = {k: float(x[0]) for k, x in out.items()}
    return out


def eci_to_ecef(r_eci, theta):
    """ECEF = R3(θ) ECI; r_eci (N,3) or (3,), θ scalar or (N,)."""
    r, single = _rows(r_eci)
    th = np.broadcast_to(np.asarray(theta, dtype=float), (r.shape[0],))
    c, s = np.cos(th), np.sin(th)
    out = np.stack([c * r[:, 0] + s * r[:, 1], -s * r[:, 0] + c * r[:, 1], r[:, 2]], axis=1)
    return out[0] if single else out


def geodetic(r_ecef):
    """WGS-84 geodetic (lat_rad, lon_rad, height_m) of ECEF points (3,) or (N,3).

    Fixed-point iteration φ ← atan2(z + e² N(φ) sin φ, p) (contracts by ~e² per step), then
    h = p cos φ + z sin φ − a √(1 − e² sin² φ), which is well conditioned at any latitude.
    """
    r, single = _rows(r_ecef)
    x, y, z = r[:, 0], r[:, 1], r[:, 2]
    p = np.hypot(x, y)
    lon = np.arctan2(y, x)
    lat = np.arctan2(z, p * (1.0 - WGS84_E2))
    for _ in range(30):
        s = np.sin(lat)
        n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * s * s)
        new = np.arctan2(z + WGS84_E2 * n * s, p)
        done = np.max(np.abs(new - lat)) < 1e-15 if new.size else True
        lat = new
        if done:
            break
    s, c = np.sin(lat), np.cos(lat)
    h = p * c + z * s - WGS84_A * np.sqrt(1.0 - WGS84_E2 * s * s)
    if single:
        return float(lat[0]), float(lon[0]), float(h[0])
    return lat, lon, h


def eci_to_lvlh_matrix(r_chief, v_chief):
    """Rows x, y, z of the chief's LVLH frame in ECI ([AERO] eq. 23): z = r/|r|, y = r×v/|r×v|, x = y×z.
    Returns (N,3,3) (or (3,3) for single vectors) mapping ECI vectors to LVLH."""
    r, single = _rows(r_chief)
    v, _ = _rows(v_chief)
    z = _unit(r)
    y = _unit(np.cross(r, v))
    x = np.cross(y, z)
    m = np.stack([x, y, z], axis=1)
    return m[0] if single else m


def relative_lvlh(r_chief, v_chief, r_deputy, v_deputy):
    """Deputy relative state in the chief's LVLH frame, velocity as seen in the rotating frame:
    r_lvlh = G (r_d − r_c), v_lvlh = G (v_d − v_c − ω × (r_d − r_c)), ω = r_c × v_c / |r_c|² (ECI).
    Same convention as common/math/frames.cpp. Inputs (3,) or (N,3); returns (r_lvlh, v_lvlh)."""
    rc, single = _rows(r_chief)
    vc, _ = _rows(v_chief)
    rd, _ = _rows(r_deputy)
    vd, _ = _rows(v_deputy)
    g = eci_to_lvlh_matrix(rc, vc).reshape(-1, 3, 3)
    w = np.cross(rc, vc) / _dot(rc, rc)[:, None]
    dr = rd - rc
    dv = vd - vc - np.cross(w, dr)
    r_l = np.einsum("nij,nj->ni", g, dr)
    v_l = np.einsum("nij,nj->ni", g, dv)
    return (r_l[0], v_l[0]) if single else (r_l, v_l)


def si_prefix(values, unit):
    """(factor, unit label) so that values * factor have magnitudes about 1..1000: 2e-5 N·m -> (1e6, 'µN·m')."""
    a = np.asarray(values, dtype=float)
    a = np.abs(a[np.isfinite(a)])
    peak = float(a.max()) if a.size else 0.0
    for factor, prefix in ((1.0, ""), (1e3, "m"), (1e6, "µ"), (1e9, "n")):
        if peak * factor >= 1.0:
            return factor, prefix + unit
    return (1.0, unit) if peak == 0.0 else (1e9, "n" + unit)


def ensure_span(ax, which, min_span):
    """Widen the x or y limits of ax around their centre to at least min_span (a constant signal then shows as
    a flat line instead of an axis of magnified rounding noise)."""
    get, put = (ax.get_xlim, ax.set_xlim) if which == "x" else (ax.get_ylim, ax.set_ylim)
    lo, hi = get()
    if not (np.isfinite(lo) and np.isfinite(hi)) or abs(hi - lo) >= min_span:
        return
    mid = 0.5 * (lo + hi)
    put(mid - 0.5 * min_span, mid + 0.5 * min_span)


def tidy_axes(fig, rel_span=1e-4):
    """For every linear axis: a span of at least rel_span × its magnitude, and plain tick labels (no
    '1e-8+9.79e3' offset notation)."""
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        for which in ("x", "y"):
            axis = ax.xaxis if which == "x" else ax.yaxis
            if axis.get_scale() != "linear":
                continue
            lo, hi = ax.get_xlim() if which == "x" else ax.get_ylim()
            ensure_span(ax, which, rel_span * max(abs(lo), abs(hi)))
            fmt = axis.get_major_formatter()
            if isinstance(fmt, matplotlib.ticker.ScalarFormatter):
                fmt.set_useOffset(False)


def decimate_indices(n, max_points=MAX_POINTS):
    """Indices of at most max_points (+1 for the last sample) evenly strided samples of a series of length n."""
    if n <= max_points:
        return np.arange(n)
    stride = int(math.ceil(n / max_points))
    idx = np.arange(0, n, stride)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return idx


def break_wraps(values_deg, jump_deg=180.0, *others):
    """Insert NaN between samples whose value jumps by more than jump_deg (e.g. longitude across ±180°), so that
    a line plot does not draw a stroke across the map. Returns the padded values and the padded `others`."""
    vals = np.asarray(values_deg, dtype=float)
    if vals.size < 2:
        return (vals,) + tuple(np.asarray(o, dtype=float) for o in others)
    cut = np.nonzero(np.abs(np.diff(vals)) > jump_deg)[0] + 1
    out = [np.insert(vals, cut, np.nan)]
    for o in others:
        out.append(np.insert(np.asarray(o, dtype=float), cut, np.nan))
    return tuple(out)


def time_axis(duration_s):
    """(divisor, unit label) for a time axis of the given span: s below 10 min, min up to 3 h, h beyond."""
    if duration_s <= 600.0:
        return 1.0, "s"
    if duration_s <= 3 * 3600.0:
        return 60.0, "min"
    return 3600.0, "h"


def orbital_period(r, v, mu):
    """Keplerian period 2π √(ā³/μ) (s) for the mean osculating semi-major axis ā of ECI states (3,) or (N,3).
    Returns NaN if there are no states or the orbit is not bound."""
    r, _ = _rows(r)
    v, _ = _rows(v)
    if r.shape[0] == 0:
        return float("nan")
    a = np.nanmean(orbital_elements(r, v, mu)["a_m"])
    return float(2.0 * np.pi * math.sqrt(a ** 3 / mu)) if np.isfinite(a) and a > 0 else float("nan")


def flag_intervals(t, flag):
    """[(t_start, t_end)] of the runs of True in flag, sampled at the times t. A sample's flag holds until the
    next sample; the flag of the last sample holds for one more sample spacing."""
    t = np.asarray(t, dtype=float)
    f = np.asarray(flag, dtype=bool)
    if f.size == 0:
        return []
    edges = np.diff(np.concatenate([[0], f.astype(np.int8), [0]]))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    t_end = np.append(t[1:], t[-1] + (t[-1] - t[-2] if t.size > 1 else 0.0))
    return [(float(t[a]), float(t_end[b - 1])) for a, b in zip(starts, ends)]


def converged_since(t, err_r, err_v, tol_r=CONVERGED_R_M, tol_v=CONVERGED_V_M_S):
    """Time from which |e_r| < tol_r and |e_v| < tol_v hold to the end of the series: the time of the first
    sample after the last one that misses either (NaN counts as a miss). None if the last sample misses."""
    t = np.asarray(t, dtype=float)
    ok = (np.asarray(err_r, dtype=float) < tol_r) & (np.asarray(err_v, dtype=float) < tol_v)
    if ok.size == 0 or not ok[-1]:
        return None
    bad = np.nonzero(~ok)[0]
    return float(t[bad[-1] + 1]) if bad.size else float(t[0])


# ----------------------------------------------------------------------------------------------------------------
# CSV tables
# ----------------------------------------------------------------------------------------------------------------
def base_name(header_cell):
    """'r_eci_m[0] (m)' -> 'r_eci_m[0]'; 'sat_id' -> 'sat_id'."""
    return header_cell.split(" (", 1)[0].strip()


class Table:
    """Columns of one CSV, keyed by header base name. Numeric columns are float64 arrays (NaN for empty cells);
    others are numpy str arrays."""

    def __init__(self, columns, n):
        self.columns = columns
        self.n = n

    def has(self, name):
        return name in self.columns

    def __getitem__(self, name):
        return self.columns[name]

    def get(self, name, default=None):
        return self.columns.get(name, default)

    def indices(self, prefix):
        """Sorted element indices present for a flattened array/sequence field: 'wheel_momentum_Nms' -> [0,1,..]."""
        out = []
        for k in self.columns:
            if k.startswith(prefix + "[") and k.endswith("]"):
                try:
                    out.append(int(k[len(prefix) + 1:-1]))
                except ValueError:
                    pass
        return sorted(out)

    def has_vec(self, prefix, n=None):
        idx = self.indices(prefix)
        return bool(idx) and (n is None or idx[:n] == list(range(n)))

    def vec(self, prefix, n=None):
        """(N, k) float array of prefix[0..k-1] (k = n, or every index present)."""
        idx = self.indices(prefix) if n is None else list(range(n))
        return np.stack([np.asarray(self.columns["%s[%d]" % (prefix, i)], dtype=float) for i in idx], axis=1)


def _convert(strings):
    """Tuple of CSV cells -> float64 array (empty -> NaN) or None if not numeric."""
    try:
        return np.array(strings, dtype=np.float64)    # fast when every cell is a number
    except ValueError:
        pass
    arr = np.array(strings, dtype=str)
    empty = arr == ""
    if empty.all():
        return np.full(arr.shape, np.nan)
    if empty.any():
        arr = np.where(empty, "nan", arr)
    try:
        return arr.astype(np.float64)
    except ValueError:
        return None


def _is_float(cell):
    try:
        float(cell)
        return True
    except ValueError:
        return False


def _read_fast(path, names, sel):
    """np.loadtxt (C parser, ~10x the csv module) for tables without empty cells or quoted strings; None when
    the first rows show either (the general reader handles them)."""
    probe = []
    with open(path, newline="") as f:
        f.readline()
        for _ in range(200):
            line = f.readline()
            if not line:
                break
            if '"' in line:
                return None
            probe.append(next(csv.reader([line])))
    if not probe:
        return None
    numeric = []
    for j in sel:
        cells = [r[j] if j < len(r) else "" for r in probe]
        if any(c == "" for c in cells):
            return None
        numeric.append(all(_is_float(c) for c in cells))
    num_cols = [j for j, isnum in zip(sel, numeric) if isnum]
    str_cols = [j for j, isnum in zip(sel, numeric) if not isnum]
    cols = {}
    try:
        n = None
        if num_cols:
            a = np.loadtxt(path, delimiter=",", skiprows=1, usecols=num_cols, dtype=np.float64, ndmin=2,
                           encoding="utf-8", comments=None)
            n = a.shape[0]
            for k, j in enumerate(num_cols):
                cols[names[j]] = a[:, k].copy()
            del a
        if str_cols:
            a = np.loadtxt(path, delimiter=",", skiprows=1, usecols=str_cols, dtype=str, ndmin=2,
                           encoding="utf-8", comments=None)
            if n is not None and a.shape[0] != n:
                return None
            n = a.shape[0]
            for k, j in enumerate(str_cols):
                cols[names[j]] = a[:, k].copy()
    except (ValueError, IndexError):
        return None
    return Table(cols, n or 0)


def read_table(path, want=None):
    """Read a CSV exported by `constellation plot` column-wise into a Table.

    want: optional iterable of base names or field prefixes ('r_eci_m' selects r_eci_m[0..]) to keep; the other
    columns are skipped (saves memory on 10^6-row tables). Large tables without empty cells or quoted strings go
    through np.loadtxt; the others through the csv module, converted to numpy CHUNK_ROWS rows at a time.
    """
    with open(path, newline="") as f:
        header = next(csv.reader([f.readline()]), None)
    if header:
        names = [base_name(h) for h in header]
        sel = [j for j, nm in enumerate(names) if want is None or nm in want or nm.split("[", 1)[0] in want]
        if sel and os.path.getsize(path) >= FAST_PATH_MIN_BYTES:
            t = _read_fast(path, names, sel)
            if t is not None:
                return t
    with open(path, newline="") as f:
        rd = csv.reader(f)
        header = next(rd, None)
        if not header:
            return Table({}, 0)
        names = [base_name(h) for h in header]
        sel = []
        for j, nm in enumerate(names):
            if want is None or nm in want or nm.split("[", 1)[0] in want:
                sel.append(j)
        if not sel:
            return Table({}, 0)
        width = len(header)
        getter = itemgetter(*sel)
        parts = {j: [] for j in sel}
        numeric = {j: True for j in sel}
        n = 0

        def flush(chunk):
            if not chunk:
                return
            cols = list(zip(*chunk)) if len(sel) > 1 else [tuple(c for c in chunk)]
            for j, col in zip(sel, cols):
                if numeric[j]:
                    conv = _convert(col)
                    if conv is None:
                        numeric[j] = False
                        parts[j] = [p.astype(str) if p.dtype != np.float64 else _float_strings(p)
                                    for p in parts[j]]
                        parts[j].append(np.array(col, dtype=str))
                    else:
                        parts[j].append(conv)
                else:
                    parts[j].append(np.array(col, dtype=str))

        chunk = []
        for row in rd:
            if not row:
                continue
            if len(row) < width:
                row = row + [""] * (width - len(row))
            chunk.append(getter(row))
            if len(chunk) >= CHUNK_ROWS:
                n += len(chunk)
                flush(chunk)
                chunk = []
        n += len(chunk)
        flush(chunk)
    cols = {}
    for j in sel:
        if parts[j]:
            cols[names[j]] = np.concatenate(parts[j]) if len(parts[j]) > 1 else parts[j][0]
        else:
            cols[names[j]] = np.zeros(0)
    return Table(cols, n)


def _float_strings(a):
    return np.array(["" if np.isnan(x) else repr(float(x)) for x in a], dtype=str)


def to_bool(col):
    """0/1, true/false, True/False cells -> bool array."""
    a = np.asarray(col)
    if a.dtype.kind == "f":
        return np.nan_to_num(a) != 0
    low = np.char.lower(a.astype(str))
    return (low == "true") | (low == "1") | (low == "1.0")


def group_by(table, key):
    """{value of column key: indices sorted by step (or t_s), one row per step (the last one recorded)}."""
    if not table.has(key) or table.n == 0:
        return {}
    ids = np.asarray(table[key]).astype(str)
    order_col = table.get("step")
    if order_col is None:
        order_col = table.get("t_s")
    out = {}
    for sid in _ordered_unique(ids):
        idx = np.nonzero(ids == sid)[0]
        if order_col is not None:
            oc = np.asarray(order_col, dtype=float)[idx]
            o = np.argsort(oc, kind="stable")
            idx, oc = idx[o], oc[o]
            # keep the last row of each duplicated step (re-published samples)
            keep = np.append(oc[1:] != oc[:-1], True)
            idx = idx[keep]
        out[sid] = idx
    return out


def _ordered_unique(a):
    _, first = np.unique(a, return_index=True)
    return [a[i] for i in sorted(first)]


# ----------------------------------------------------------------------------------------------------------------
# The report
# ----------------------------------------------------------------------------------------------------------------
class Report:
    def __init__(self, data_dir, out_dir):
        self.data_dir = data_dir
        self.out_dir = out_dir
        self.figures = []      # (file name, caption)
        self.notes = []        # why something was left out
        self.summaries = []    # one-line results shown above the figures
        self.info = {}
        self.env_model = None
        self.colors = {}
        self.styles = {}

    # --- input ---------------------------------------------------------------------------------------------
    def table_path(self, topic):
        return os.path.join(self.data_dir, topic.replace("/", "_") + ".csv")

    def load(self, topic, want=None):
        p = self.table_path(topic)
        if not os.path.isfile(p):
            return None
        t = read_table(p, want)
        return t if t.n > 0 else None

    def note(self, text):
        self.notes.append(text)
        print("note: " + text, file=sys.stderr)

    def summary(self, text):
        self.summaries.append(text)
        print("summary: " + text)

    def constant(self, name, default):
        """From run_info.json, else the environment_model table, else the default."""
        if name in self.info and self.info[name] is not None:
            return float(self.info[name])
        if self.env_model is not None and self.env_model.has(name):
            val = np.asarray(self.env_model[name])
            if val.dtype.kind == "f" and val.size and np.isfinite(val[-1]):
                return float(val[-1])
        return default

    # --- output --------------------------------------------------------------------------------------------
    def save(self, fig, name, caption):
        path = os.path.join(self.out_dir, name)
        tidy_axes(fig)
        fig.savefig(path, dpi=DPI, bbox_inches="tight")
        plt.close(fig)
        self.figures.append((name, caption))
        print("wrote " + path)

    def color(self, key):
        if key not in self.colors:
            n = len(self.colors)
            cmap = plt.get_cmap("tab10" if len(self.sat_ids) <= 10 else "tab20")
            self.colors[key] = cmap(n % cmap.N)
            # formation members often overlap exactly: alternate the dash pattern so every line stays visible
            self.styles[key] = ["-", "--", "-.", ":"][n % 4]
        return self.colors[key]

    def sty(self, key):
        """Line keyword arguments of a satellite: its colour and dash pattern."""
        return {"color": self.color(key), "ls": self.styles[key], "lw": 1.1}

    def tx(self, t):
        return np.asarray(t, dtype=float) / self.t_div

    def time_label(self):
        epoch = self.info.get("epoch_utc")
        return "time (%s)%s" % (self.t_unit, (" since " + epoch) if epoch else "")

    @staticmethod
    def legend(ax, n_entries, **kw):
        if n_entries == 0:
            return
        if n_entries <= 6:
            ax.legend(loc=kw.pop("loc", "best"), fontsize="small", **kw)
        else:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small",
                      ncol=int(math.ceil(n_entries / 12.0)), **kw)

    # --- run --------------------------------------------------------------------------------------------------
    def run(self):
        info_path = os.path.join(self.data_dir, "run_info.json")
        if os.path.isfile(info_path):
            with open(info_path) as f:
                self.info = json.load(f)
        else:
            self.note("no run_info.json: run facts taken from the tables only")

        self.state = self.load("cs/satellite_state", want={"sat_id", "step", "t_s", "r_eci_m", "v_eci_m_s",
                                                           "mass_kg"})
        if self.state is None or not self.state.has("sat_id") or not self.state.has_vec("r_eci_m", 3) \
                or not self.state.has_vec("v_eci_m_s", 3):
            raise SystemExit("plot_run: %s has no satellite-state table (cs_satellite_state.csv with sat_id, "
                             "r_eci_m[0..2], v_eci_m_s[0..2]); nothing to plot" % self.data_dir)
        self.env_model = self.load("cs/environment_model")

        self.mu = self.constant("mu_m3_s2", DEFAULT_MU)
        self.we = self.constant("earth_rotation_rad_s", DEFAULT_EARTH_ROTATION)
        self.theta0 = self.constant("earth_angle_at_epoch_rad", float("nan"))
        if not math.isfinite(self.theta0):
            self.theta0 = 0.0
            self.note("Earth angle at epoch unknown (neither run_info.json nor cs_environment_model.csv): "
                      "longitudes assume θ0 = 0")

        self.groups = group_by(self.state, "sat_id")
        listed = [str(s) for s in self.info.get("satellites", []) or []]
        self.sat_ids = [s for s in listed if s in self.groups] + [s for s in self.groups if s not in listed]
        for s in listed:
            if s not in self.groups:
                self.note("satellite %s is listed in run_info.json but has no state rows" % s)
        for s in self.sat_ids:
            self.color(s)
        self.sat = {}
        for s in self.sat_ids:
            idx = self.groups[s]
            t = self._time(self.state, idx)
            self.sat[s] = {"t": t, "step": self._steps(self.state, idx, t),
                           "r": self.state.vec("r_eci_m", 3)[idx], "v": self.state.vec("v_eci_m_s", 3)[idx]}
        t_all = np.concatenate([d["t"] for d in self.sat.values()])
        self.t_min, self.t_max = float(np.nanmin(t_all)), float(np.nanmax(t_all))
        span = float(self.info.get("duration_s") or 0.0) or (self.t_max - self.t_min)
        self.t_div, self.t_unit = time_axis(span)

        os.makedirs(self.out_dir, exist_ok=True)
        self.fig_ground_track()
        self.fig_altitude()
        self.fig_orbital_elements()
        env = self.load("cs/environment_sample")
        if env is None:
            self.note("no cs_environment_sample.csv: density, magnetic-field and eclipse figures left out")
        else:
            self.env = env
            env_groups = self._env_groups(env)
            self.fig_density(env_groups)
            self.fig_magnetic(env_groups)
            self.fig_eclipse(env_groups)
        self.fig_relative()
        adcs = self.load("cs/adcs_telemetry")
        if adcs is None:
            self.note("no cs_adcs_telemetry.csv: attitude-error, wheel, dipole figures left out")
        else:
            self.fig_adcs(adcs)
        cmd = self.load("cs/attitude_command")
        if cmd is not None:
            self.fig_attitude_command(cmd)
        ft = self.load("cs/formation_telemetry")
        if ft is not None:
            self.fig_formation(ft)
        elif self.info.get("pairs"):
            self.note("no cs_formation_telemetry.csv: formation deviation, trajectory, control and plate "
                      "figures left out")
        self.write_index()

    def _time(self, table, idx):
        if table.has("t_s"):
            return np.asarray(table["t_s"], dtype=float)[idx]
        step_s = float(self.info.get("step_s") or 1.0)
        return np.asarray(table["step"], dtype=float)[idx] * step_s

    def _steps(self, table, idx, t):
        if table.has("step"):
            return np.asarray(table["step"], dtype=float)[idx].astype(np.int64)
        step_s = float(self.info.get("step_s") or 1.0)
        return np.rint(t / step_s).astype(np.int64)

    def _env_groups(self, env):
        out = {}
        for s, idx in group_by(env, "sat_id").items():
            d = {"t": self._time(env, idx), "idx": idx}
            d["step"] = self._steps(env, idx, d["t"])
            out[s] = d
        for s in out:
            self.color(s)
        return out

    def _ordered(self, keys):
        return [s for s in self.sat_ids if s in keys] + [s for s in keys if s not in self.sat_ids]

    # --- 1 ground track -------------------------------------------------------------------------------------
    def geodetic_of(self, s):
        d = self.sat[s]
        if "lat" not in d:
            theta = self.theta0 + self.we * d["t"]
            lat, lon, h = geodetic(eci_to_ecef(d["r"], theta))
            d["lat"], d["lon"], d["h"] = np.degrees(lat), np.degrees(lon), h
        return d

    def fig_ground_track(self):
        fig, ax = plt.subplots(figsize=(11, 5.8))
        for s in self.sat_ids:
            d = self.geodetic_of(s)
            k = decimate_indices(len(d["t"]))
            lon, lat = break_wraps(d["lon"][k], 180.0, d["lat"][k])
            c = self.color(s)
            ax.plot(lon, lat, label=s, **self.sty(s))
            ax.plot(d["lon"][0], d["lat"][0], "o", color=c, ms=7, mec="k")
            ax.plot(d["lon"][-1], d["lat"][-1], "s", color=c, ms=7, mec="k")
        ax.set_xlim(-180, 180)
        ax.set_ylim(-90, 90)
        ax.set_xticks(np.arange(-180, 181, 30))
        ax.set_yticks(np.arange(-90, 91, 30))
        ax.set_xticks(np.arange(-180, 181, 10), minor=True)
        ax.set_yticks(np.arange(-90, 91, 10), minor=True)
        ax.grid(True, which="major", lw=0.8, alpha=0.6)
        ax.grid(True, which="minor", lw=0.4, alpha=0.25)
        ax.axhline(0, color="k", lw=0.8)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlabel("geodetic longitude (deg)")
        ax.set_ylabel("geodetic latitude (deg)")
        ax.set_title("Ground track (WGS-84), %s" % self._span_text())
        handles, labels = ax.get_legend_handles_labels()
        handles += [Line2D([], [], ls="", marker="o", color="w", mec="k", ms=7),
                    Line2D([], [], ls="", marker="s", color="w", mec="k", ms=7)]
        labels += ["start", "end"]
        ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small",
                  ncol=int(math.ceil(len(labels) / 20.0)))
        self.save(fig, "ground_track.png",
                  "Ground track: geodetic latitude/longitude of each satellite (circle = start, square = end).")

    def _span_text(self):
        return "%.4g %s" % ((self.t_max - self.t_min) / self.t_div, self.t_unit)

    # --- 2 altitude -------------------------------------------------------------------------------------------
    def fig_altitude(self):
        # Two altitudes: above the WGS-84 ellipsoid (what the density model uses), and r − R_mean with the mean
        # Earth radius, the "altitude" of [AERO] (its Fig. 17 shows the J2 swing of r − 6371 km).
        r_mean_m = float(self.info.get("mean_earth_radius_m", 6371e3))
        fig, axes = plt.subplots(2, 1, figsize=(10, 7.5), sharex=True)
        lo, hi, swing = [], [], []
        for s in self.sat_ids:
            d = self.geodetic_of(s)
            k = decimate_indices(len(d["t"]))
            axes[0].plot(self.tx(d["t"][k]), d["h"][k] / 1e3, label=s, **self.sty(s))
            lo.append(np.min(d["h"]))
            hi.append(np.max(d["h"]))
            rr = np.linalg.norm(self.sat[s]["r"], axis=1) - r_mean_m
            swing.append(np.max(rr) - np.min(rr))
            axes[1].plot(self.tx(self.sat[s]["t"][k]), rr[k] / 1e3, label=s, **self.sty(s))
        axes[0].set_ylabel("geodetic altitude (km)")
        axes[0].set_title("Geodetic altitude above WGS-84")
        axes[1].set_ylabel("r − %.0f km (km)" % (r_mean_m / 1e3))
        axes[1].set_title("Radius minus the mean Earth radius (peak to peak %.1f km)" % (max(swing) / 1e3))
        for ax in axes:
            ax.grid(True, alpha=0.5)
            ax.ticklabel_format(axis="y", useOffset=False)
        axes[1].set_xlabel(self.time_label())
        self.legend(axes[0], len(self.sat_ids))
        fig.tight_layout()
        self.save(fig, "altitude.png",
                  "Geodetic altitude above the WGS-84 ellipsoid (%.1f to %.1f km over the run), and the radius "
                  "minus the mean Earth radius %.0f km, whose swing (%.1f km peak to peak) is the J2 effect "
                  "[AERO] Fig. 17 shows." % (min(lo) / 1e3, max(hi) / 1e3, r_mean_m / 1e3, max(swing) / 1e3))

    # --- 3 orbital elements -----------------------------------------------------------------------------------
    def fig_orbital_elements(self):
        fig, axes = plt.subplots(2, 3, figsize=(14, 7.5), sharex=True)
        # (element, label, scale, unwrap, wrap at 360, smallest y span shown: constant elements give a flat
        # line instead of a magnified rounding noise axis)
        panels = [("a_m", "semi-major axis a (km)", 1e-3, False, False, 0.01),
                  ("e", "eccentricity e", 1.0, False, False, 1e-5),
                  ("i_rad", "inclination i (deg)", 180 / np.pi, False, False, 1e-3),
                  ("raan_rad", "RAAN Ω (deg)", 180 / np.pi, True, False, 1e-2),
                  ("argp_rad", "argument of perigee ω (deg)", 180 / np.pi, False, True, 0),
                  ("u_rad", "argument of latitude u = ω + ν (deg)", 180 / np.pi, False, True, 0)]
        for s in self.sat_ids:
            d = self.sat[s]
            k = decimate_indices(len(d["t"]))
            el = orbital_elements(d["r"][k], d["v"][k], self.mu)
            t = self.tx(d["t"][k])
            for ax, (key, label, scale, unwrap, wrap, _) in zip(axes.flat, panels):
                y = el[key]
                if unwrap:
                    y = np.unwrap(y)
                    y = y - 2 * np.pi * np.floor(y[0] / (2 * np.pi))
                y = y * scale
                tt = t
                if wrap:
                    y, tt = break_wraps(y, 180.0, t)
                ax.plot(tt, y, label=s, **self.sty(s))
        for ax, (key, label, _, _, wrap, min_span) in zip(axes.flat, panels):
            ax.set_ylabel(label)
            ax.set_title(label.split(" (")[0])
            ax.grid(True, alpha=0.5)
            if min_span:
                ensure_span(ax, "y", min_span)
            if key == "e" and ax.get_ylim()[0] < 0:
                lo, hi = ax.get_ylim()
                ax.set_ylim(0.0, hi - lo)
            if key in ("a_m", "i_rad", "raan_rad"):
                ax.ticklabel_format(axis="y", useOffset=False, style="plain")
            if wrap:
                ax.set_ylim(0, 360)
                ax.set_yticks(np.arange(0, 361, 60))
        for ax in axes[1]:
            ax.set_xlabel(self.time_label())
        self.legend(axes[0, 2], len(self.sat_ids))
        fig.suptitle("Osculating orbital elements (μ = %.9g m³/s²)" % self.mu)
        fig.tight_layout()
        self.save(fig, "orbital_elements.png",
                  "Osculating Keplerian elements from the ECI states: a, e, i, RAAN, argument of perigee and "
                  "argument of latitude (ω is ill-defined for near-circular orbits).")

    # --- 4 density --------------------------------------------------------------------------------------------
    def fig_density(self, env_groups):
        env = self.env
        if not env.has("density_kg_m3"):
            self.note("cs_environment_sample.csv has no density_kg_m3 column: density figure left out")
            return
        rho = np.asarray(env["density_kg_m3"], dtype=float)
        if not np.any(rho > 0):
            self.note("density is zero everywhere (atmosphere model none?): density figure left out")
            return
        hs = np.asarray(env["density_scale_height_m"], dtype=float) if env.has("density_scale_height_m") \
            else np.zeros_like(rho)
        with_h = bool(np.any(np.nan_to_num(hs) != 0))
        fig, axes = plt.subplots(2 if with_h else 1, 1, figsize=(10, 7.5 if with_h else 5), sharex=True,
                                 squeeze=False)
        axes = axes[:, 0]
        keys = self._ordered(list(env_groups))
        for s in keys:
            d = env_groups[s]
            k = d["idx"][decimate_indices(len(d["idx"]))]
            t = self.tx(self._time(env, k))
            r = np.where(rho[k] > 0, rho[k], np.nan)
            axes[0].semilogy(t, r, label=s, **self.sty(s))
            if with_h:
                axes[1].plot(t, hs[k] / 1e3, label=s, **self.sty(s))
        # The constant density a formation controller assumes ([AERO]: 1e-11 kg/m³), when the run's density is
        # near it: the figure shows how far the truth departs from it.
        ref = float(self.info.get("reference_density_kg_m3", 1e-11))
        pos = rho[rho > 0]
        ref_note = ""
        if pos.size and pos.min() / 3 < ref < pos.max() * 3:
            axes[0].axhline(ref, color="k", linestyle="--", linewidth=1,
                            label="%.3g kg/m³ (constant assumed by [AERO]'s controller)" % ref)
            ref_note = "; the true density ranges from %.2f to %.2f times the constant %.3g kg/m³" % (
                pos.min() / ref, pos.max() / ref, ref)
        lo, hi = axes[0].get_ylim()
        if lo > 0 and hi / lo < 1.5:          # nearly constant density: keep the log axis readable
            mid = math.sqrt(lo * hi)
            axes[0].set_ylim(mid / 1.25, mid * 1.25)
        if lo > 0 and hi / lo < 100:          # less than two decades: label the minor ticks too
            axes[0].yaxis.set_minor_formatter(matplotlib.ticker.LogFormatterSciNotation(
                labelOnlyBase=False, minor_thresholds=(3, 3)))
        axes[0].set_ylabel("density ρ (kg/m³)")
        model = self._model_name("atmosphere_model")
        axes[0].set_title("Atmospheric density along the orbit" + (" (%s model)" % model if model else ""))
        axes[0].grid(True, which="both", alpha=0.4)
        self.legend(axes[0], len(keys) + (1 if ref_note else 0))
        if with_h:
            axes[1].set_ylabel("density scale height H (km)")
            axes[1].set_title("Local density scale height H = −ρ / (dρ/dh)")
            axes[1].grid(True, alpha=0.5)
        axes[-1].set_xlabel(self.time_label())
        fig.tight_layout()
        self.save(fig, "density.png",
                  "Atmospheric density at each satellite (log scale)%s; drives the drag and the "
                  "differential aerodynamic control%s." % (" and the local scale height" if with_h else "",
                                                           ref_note))

    def _model_name(self, col):
        if self.env_model is not None and self.env_model.has(col):
            v = self.env_model[col]
            if v.size and v.dtype.kind in "US":
                return str(v[-1])
        return ""

    # --- 5 magnetic field -----------------------------------------------------------------------------------
    def fig_magnetic(self, env_groups):
        env = self.env
        if not env.has_vec("b_eci_T", 3):
            self.note("cs_environment_sample.csv has no b_eci_T columns: magnetic-field figure left out")
            return
        b = env.vec("b_eci_T", 3) * 1e6
        if not np.any(np.nan_to_num(b) != 0):
            self.note("magnetic field is zero everywhere (magnetic model none?): magnetic-field figure left out")
            return
        bn = np.linalg.norm(b, axis=1)
        fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
        keys = self._ordered(list(env_groups))
        comps = [(bn, "|B| (µT)", "Field magnitude |B|")] + \
                [(b[:, j], "B_%s ECI (µT)" % c, "ECI component B_%s" % c) for j, c in enumerate("xyz")]
        for s in keys:
            d = env_groups[s]
            k = d["idx"][decimate_indices(len(d["idx"]))]
            t = self.tx(self._time(env, k))
            for ax, (y, _, _) in zip(axes.flat, comps):
                ax.plot(t, y[k], label=s, **self.sty(s))
        for ax, (_, lab, title) in zip(axes.flat, comps):
            ax.set_ylabel(lab)
            ax.set_title(title)
            ax.grid(True, alpha=0.5)
        for ax in axes[1]:
            ax.set_xlabel(self.time_label())
        self.legend(axes[0, 1], len(keys))
        model = self._model_name("magnetic_model")
        fig.suptitle("Geomagnetic field at the satellites" + (" (%s)" % model if model else ""))
        fig.tight_layout()
        self.save(fig, "magnetic_field.png",
                  "Geomagnetic field at each satellite: magnitude and ECI components (µT); what the "
                  "magnetorquers can act against.")

    # --- 7 eclipse --------------------------------------------------------------------------------------------
    def fig_eclipse(self, env_groups):
        env = self.env
        has_ecl = env.has("in_eclipse")
        has_sun = env.has_vec("sun_dir_eci", 3)
        if not has_ecl and not has_sun:
            return
        keys = self._ordered(list(env_groups))
        rows = int(has_ecl) + int(has_sun)
        fig, axes = plt.subplots(rows, 1, figsize=(10, 2.6 * rows + 0.3 * len(keys) * int(has_ecl) + 1),
                                 sharex=True, squeeze=False)
        axes = list(axes[:, 0])
        fractions = []
        if has_ecl:
            ax = axes.pop(0)
            flag = to_bool(env["in_eclipse"])
            for j, s in enumerate(keys):
                d = env_groups[s]
                f = flag[d["idx"]]
                fractions.append((s, float(np.mean(f)) if f.size else 0.0))
                t = self.tx(d["t"])
                # intervals from the full series (decimation could drop short eclipses); a sample's flag holds
                # until the next sample
                if f.size:
                    bars = [(a, b - a) for a, b in flag_intervals(t, f)]
                    ax.broken_barh(bars, (j, 0.8), facecolors=self.color(s), alpha=0.85)
                ax.plot([t[0], t[-1]], [j, j], color=self.color(s), lw=0.6)
            ax.set_yticks(np.arange(len(keys)) + 0.4)
            ax.set_yticklabels(["%s (%.0f %%)" % (s, 100 * fr) for s, fr in fractions])
            ax.set_ylim(-0.2, len(keys))
            ax.set_title("Eclipse (filled = in the Earth's shadow; % of time in eclipse)")
            ax.grid(True, axis="x", alpha=0.5)
        if has_sun:
            ax = axes.pop(0)
            sun = env.vec("sun_dir_eci", 3)
            for s in keys:
                d = env_groups[s]
                beta = self._beta_angle(s, d, sun[d["idx"]])
                k = decimate_indices(len(d["t"]))
                if beta is not None:
                    ax.plot(self.tx(d["t"][k]), beta[k], label=s, **self.sty(s))
            if ax.lines:
                ax.set_ylabel("β angle (deg)")
                ax.set_title("Sun β angle: elevation of the Sun above the orbit plane")
                self.legend(ax, len(ax.lines))
            else:
                d = env_groups[keys[0]]
                for j, c in enumerate("xyz"):
                    ax.plot(self.tx(d["t"]), sun[d["idx"], j], lw=1.0, label="s_" + c)
                ax.set_ylabel("Sun direction, ECI (unit)")
                ax.set_title("Sun direction (Earth → Sun)")
                self.legend(ax, 3)
            ax.grid(True, alpha=0.5)
        fig.axes[-1].set_xlabel(self.time_label())
        fig.tight_layout()
        cap = "Eclipse intervals of each satellite (cylindrical shadow)" if has_ecl else "Sun geometry"
        if has_sun:
            cap += " and the Sun β angle (angle between the Sun direction and the orbit plane)"
        self.save(fig, "eclipse.png", cap + ".")

    def _beta_angle(self, s, env_d, sun):
        if s not in self.sat:
            return None
        d = self.sat[s]
        common, ie, isat = np.intersect1d(env_d["step"], d["step"], return_indices=True)
        if common.size == 0:
            return None
        h = _unit(np.cross(d["r"][isat], d["v"][isat]))
        beta = np.full(len(env_d["step"]), np.nan)
        su = _unit(sun[ie])
        beta[ie] = np.degrees(np.arcsin(np.clip(_dot(h, su), -1, 1)))
        return beta

    # --- 6 relative motion ----------------------------------------------------------------------------------
    def fig_relative(self):
        rel = self.load("cs/relative_state")
        pairs = [tuple(map(str, p[:2])) for p in (self.info.get("pairs") or []) if len(p) >= 2]
        series = {}   # (chief, deputy) -> (t, r_lvlh, v_lvlh, source)
        if rel is not None and rel.has_vec("r_lvlh_m", 3):
            r_all = rel.vec("r_lvlh_m", 3)
            v_all = rel.vec("v_lvlh_m_s", 3) if rel.has_vec("v_lvlh_m_s", 3) else np.full_like(r_all, np.nan)
            for pair, idx in self._pair_groups(rel).items():
                series[pair] = (self._time(rel, idx), r_all[idx], v_all[idx], "cs/relative_state")
            for p in series:
                if p not in pairs:
                    pairs.append(p)
        for c, dep in pairs:
            if (c, dep) in series:
                continue
            if c not in self.sat or dep not in self.sat:
                self.note("pair %s/%s: no states of both satellites, left out of the relative figure" % (c, dep))
                continue
            a, b = self.sat[c], self.sat[dep]
            _, ia, ib = np.intersect1d(a["step"], b["step"], return_indices=True)
            if ia.size == 0:
                continue
            r_l, v_l = relative_lvlh(a["r"][ia], a["v"][ia], b["r"][ib], b["v"][ib])
            series[(c, dep)] = (a["t"][ia], r_l, v_l, "ECI states")
        pairs = [p for p in pairs if p in series]
        if not pairs:
            self.note("no formation pairs (run_info.json pairs empty, no cs_relative_state.csv): relative-motion "
                      "figure left out")
            return
        rmax = max(np.nanmax(np.abs(series[p][1])) for p in pairs)
        scale, unit = (1e3, "km") if rmax > 5e3 else (1.0, "m")
        fig, axes = plt.subplots(2, 2, figsize=(12, 9.5))
        (axz, ayz), (acomp, adist) = axes
        cmap = plt.get_cmap("tab10")
        comp_styles = ["-", "--", ":"]
        for j, p in enumerate(pairs):
            t, r_l, _, _ = series[p]
            col = cmap(j % 10) if len(pairs) > 1 else "C0"
            k = decimate_indices(len(t))
            lab = "%s → %s" % p
            x, y, z = (r_l[k, 0] / scale, r_l[k, 1] / scale, r_l[k, 2] / scale)
            axz.plot(x, z, color=col, lw=1.0, label=lab)
            axz.plot(x[0], z[0], "o", color=col, mec="k", ms=7)
            ayz.plot(y, z, color=col, lw=1.0, label=lab)
            ayz.plot(y[0], z[0], "o", color=col, mec="k", ms=7)
            tt = self.tx(t[k])
            if len(pairs) == 1:
                for c, (comp, st) in enumerate(zip("xyz", comp_styles)):
                    acomp.plot(tt, r_l[k, c] / scale, color="C%d" % c, lw=1.0, label=comp)
            else:
                for c, (comp, st) in enumerate(zip("xyz", comp_styles)):
                    acomp.plot(tt, r_l[k, c] / scale, color=col, ls=st, lw=1.0,
                               label="%s %s" % (lab, comp))
            adist.plot(tt, np.linalg.norm(r_l[k], axis=1) / scale, color=col, lw=1.0, label=lab)
        for ax in (axz, ayz):
            ax.plot(0, 0, "+", color="k", ms=12, mew=2)
            ax.grid(True, alpha=0.5)
            ensure_span(ax, "x", 1.0 / scale)     # at least 1 m: a zero component stays a line at 0
            ensure_span(ax, "y", 1.0 / scale)
            self._equal_if_sensible(ax)
        ensure_span(acomp, "y", 1.0 / scale)
        ensure_span(adist, "y", 1.0 / scale)
        axz.set_xlabel("x, along-track (%s)" % unit)
        axz.set_ylabel("z, radial (%s)" % unit)
        axz.set_title("In-plane: along-track x vs radial z")
        ayz.set_xlabel("y, cross-track / orbit normal (%s)" % unit)
        ayz.set_ylabel("z, radial (%s)" % unit)
        ayz.set_title("Cross-track y vs radial z")
        acomp.set_xlabel(self.time_label())
        acomp.set_ylabel("LVLH component (%s)" % unit)
        acomp.set_title("LVLH components vs time")
        acomp.grid(True, alpha=0.5)
        adist.set_xlabel(self.time_label())
        adist.set_ylabel("distance |r| (%s)" % unit)
        adist.set_title("Deputy–chief distance")
        adist.grid(True, alpha=0.5)
        handles = [Line2D([], [], ls="", marker="o", color="w", mec="k", ms=7),
                   Line2D([], [], ls="", marker="+", color="k", ms=12, mew=2)]
        h0, l0 = axz.get_legend_handles_labels()
        axz.legend(h0 + handles, l0 + ["start", "chief"], fontsize="small", loc="best")
        self.legend(acomp, len(acomp.lines))
        fig.suptitle("Relative motion in the chief's LVLH frame (z radial out, y orbit normal, x = y × z)")
        fig.tight_layout()
        src = sorted(set(series[p][3] for p in pairs))
        self.save(fig, "relative_lvlh.png",
                  "Deputy position relative to its chief in the chief's LVLH frame (from %s): in-plane and "
                  "cross-track trajectories, components and distance; %s."
                  % (" and ".join(src), ", ".join("%s → %s" % p for p in pairs)))

    @staticmethod
    def _equal_if_sensible(ax):
        x0, x1 = ax.get_xlim()
        y0, y1 = ax.get_ylim()
        wx, wy = abs(x1 - x0), abs(y1 - y0)
        if wx > 0 and wy > 0 and 0.1 < wx / wy < 10:
            ax.set_aspect("equal", adjustable="datalim")

    # --- 8 ADCS ---------------------------------------------------------------------------------------------
    def fig_adcs(self, adcs):
        groups = group_by(adcs, "sat_id")
        keys = self._ordered(list(groups))
        for s in keys:
            self.color(s)
        t_of = {s: self._time(adcs, groups[s]) for s in keys}
        modes = self._mode_changes(adcs, groups, t_of)

        def mark_modes(ax, sats, annotate):
            for s in sats:
                for t, m in modes.get(s, [])[1:]:
                    ax.axvline(self.tx(t), color=self.color(s), ls="--", lw=0.9, alpha=0.8)
                    if annotate:
                        ax.annotate(m, xy=(self.tx(t), 1.0), xycoords=("data", "axes fraction"),
                                    xytext=(2, -2), textcoords="offset points", rotation=90, va="top",
                                    fontsize="small", color=self.color(s),
                                    bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.8))

        mode_caption = self._mode_caption(modes)

        # attitude and rate errors
        if adcs.has_vec("attitude_error_rad", 3):
            with_rate = adcs.has_vec("rate_error_rad_s", 3)
            fig, axes = plt.subplots(2 if with_rate else 1, 3, figsize=(15, 7.5 if with_rate else 4.2),
                                     sharex=True, squeeze=False)
            att = np.degrees(adcs.vec("attitude_error_rad", 3))
            fa, ua = si_prefix(att, "deg")
            att *= fa
            rate, ur = None, "deg/s"
            if with_rate:
                rate = np.degrees(adcs.vec("rate_error_rad_s", 3))
                fr, ur = si_prefix(rate, "deg/s")
                rate *= fr
            for s in keys:
                idx = groups[s]
                k = decimate_indices(len(idx))
                t = self.tx(t_of[s][k])
                for j in range(3):
                    axes[0, j].plot(t, att[idx[k], j], label=s, **self.sty(s))
                    if with_rate:
                        axes[1, j].plot(t, rate[idx[k], j], label=s, **self.sty(s))
            for j, c in enumerate("xyz"):
                axes[0, j].set_title("attitude error about body %s" % c)
                axes[0, j].set_ylabel("error angle %s (%s)" % (c, ua))
                mark_modes(axes[0, j], keys, True)
                if with_rate:
                    axes[1, j].set_title("rate error about body %s" % c)
                    axes[1, j].set_ylabel("rate error %s (%s)" % (c, ur))
                    mark_modes(axes[1, j], keys, False)
            for ax in axes.flat:
                ax.grid(True, alpha=0.5)
            for ax in axes[-1]:
                ax.set_xlabel(self.time_label())
            self.legend(axes[0, 2], len(keys))
            fig.suptitle("Attitude control errors (dashed verticals: ADCS mode changes)")
            fig.tight_layout()
            self.save(fig, "attitude_errors.png",
                      "Attitude error angles (%s)%s per body axis; %s"
                      % (ua, " and rate errors (%s)" % ur if with_rate else "", mode_caption))

        # wheels: one panel per satellite, one line per wheel
        for field, fname, ylabel, unit, title, cap in [
                ("wheel_momentum_Nms", "wheel_momenta.png", "momentum", "N·m·s", "Reaction-wheel momenta",
                 "Stored angular momentum of every reaction wheel (%s), one panel per satellite; saturation "
                 "and failed wheels show here; "),
                ("wheel_torque_Nm", "wheel_torques.png", "torque", "N·m", "Reaction-wheel torques",
                 "Torque of every reaction wheel (%s), one panel per satellite; "),
                ("friction_estimate_Nm", "friction_estimates.png", "friction estimate", "N·m",
                 "Estimated wheel friction torques",
                 "Friction torque estimated for every wheel (%s), one panel per satellite; ")]:
            wheels = adcs.indices(field)
            if not wheels:
                continue
            data = adcs.vec(field)
            if not np.any(np.isfinite(data)):
                continue
            if field == "friction_estimate_Nm" and not np.any(np.nan_to_num(data) != 0):
                continue
            factor, unit = si_prefix(data, unit)
            data = data * factor
            ylabel = "%s (%s)" % (ylabel, unit)
            cap = cap % unit
            ncol = 1 if len(keys) <= 3 else 2
            nrow = int(math.ceil(len(keys) / ncol))
            fig, axes = plt.subplots(nrow, ncol, figsize=(10 if ncol == 1 else 14, max(4.5, 2.8 * nrow)),
                                     sharex=True, squeeze=False)
            for n, s in enumerate(keys):
                ax = axes.flat[n]
                idx = groups[s]
                k = decimate_indices(len(idx))
                t = self.tx(t_of[s][k])
                for w in range(data.shape[1]):
                    col = data[idx[k], w]
                    if np.any(np.isfinite(col)):
                        ax.plot(t, col, lw=1.0, color="C%d" % (w % 10), label="wheel %d" % (wheels[w] + 1))
                if ax.lines and len(keys) <= 3:
                    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
                mark_modes(ax, [s], True)
                ax.set_title("%s — %s" % (title, s))
                ax.set_ylabel(ylabel)
                ax.grid(True, alpha=0.5)
            for ax in list(axes.flat)[len(keys):]:
                ax.set_visible(False)
            for ax in axes[-1]:
                ax.set_xlabel(self.time_label())
            fig.tight_layout()
            if len(keys) > 3:   # wheel colours are the same in every panel: one legend above them all
                h = [Line2D([], [], color="C%d" % (w % 10)) for w in range(data.shape[1])]
                fig.legend(h, ["wheel %d" % (w + 1) for w in wheels], loc="lower center", ncol=len(wheels),
                           bbox_to_anchor=(0.5, 1.0), fontsize="small")
            self.save(fig, fname, cap + mode_caption)

        if adcs.has_vec("dipole_Am2", 3):
            dip = adcs.vec("dipole_Am2", 3)
            fd, ud = si_prefix(dip, "A·m²")
            dip = dip * fd
            fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
            for s in keys:
                idx = groups[s]
                k = decimate_indices(len(idx))
                t = self.tx(t_of[s][k])
                for j in range(3):
                    axes[j].plot(t, dip[idx[k], j], label=s, **self.sty(s))
            for j, c in enumerate("xyz"):
                axes[j].set_ylabel("m_%s body (%s)" % (c, ud))
                axes[j].grid(True, alpha=0.5)
                mark_modes(axes[j], keys, j == 0)
            axes[0].set_title("Magnetorquer dipole (body axes)")
            axes[-1].set_xlabel(self.time_label())
            self.legend(axes[0], len(keys))
            fig.tight_layout()
            self.save(fig, "dipole.png", "Commanded magnetorquer dipole per body axis (%s); " % ud + mode_caption)

    def _mode_changes(self, adcs, groups, t_of):
        out = {}
        if not adcs.has("mode"):
            return out
        mode = np.asarray(adcs["mode"]).astype(str)
        for s, idx in groups.items():
            m = mode[idx]
            if m.size == 0:
                continue
            ch = np.nonzero(m[1:] != m[:-1])[0] + 1
            out[s] = [(t_of[s][0], m[0])] + [(t_of[s][i], m[i]) for i in ch]
        return out

    def _mode_caption(self, modes):
        if not modes:
            return "no mode column."
        parts = []
        steady = {}
        for s, ch in modes.items():
            if len(ch) == 1:
                steady.setdefault(ch[0][1], []).append(s)
            else:
                seq = ", ".join("'%s' at %.4g %s" % (m, t / self.t_div, self.t_unit) for t, m in ch[1:6])
                more = " …" if len(ch) > 6 else ""
                parts.append("%s starts in '%s', then %s%s" % (s, ch[0][1], seq, more))
        for m, sats in steady.items():
            who = ", ".join(sats) if len(sats) <= 4 else "%d other satellites" % len(sats)
            parts.append("%s stay%s in '%s'" % (who, "s" if len(sats) == 1 else "", m))
        return "dashed verticals mark mode changes (" + "; ".join(parts) + ")."

    # --- formation commands ---------------------------------------------------------------------------------
    def fig_attitude_command(self, cmd):
        """attitude_command.png: what the formation controller commands each target, per target satellite —
        the plate angles θ, φ (the current AttitudeCommand), or u (older recordings carry u_commanded_m_s2)."""
        if not cmd.has("target_sat_id"):
            return
        groups = group_by(cmd, "target_sat_id")
        keys = self._ordered(list(groups))
        for s in keys:
            self.color(s)
        if cmd.has_vec("u_commanded_m_s2", 3):
            self._fig_commanded_u(cmd, groups, keys)
        elif cmd.has("theta_rad") and cmd.has("phi_rad"):
            self._fig_commanded_plates(cmd, groups, keys)

    def _fig_commanded_u(self, cmd, groups, keys):
        u = cmd.vec("u_commanded_m_s2", 3) * 1e6
        fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
        for s in keys:
            idx = groups[s]
            k = decimate_indices(len(idx))
            t = self.tx(self._time(cmd, idx[k]))
            for j in range(3):
                axes[j].plot(t, u[idx[k], j], label=s, **self.sty(s))
        for j, c in enumerate("xyz"):
            axes[j].set_ylabel("u_%s LVLH (µm/s²)" % c)
            axes[j].grid(True, alpha=0.5)
        axes[0].set_title("Commanded control acceleration (chief's LVLH), per target satellite")
        axes[-1].set_xlabel(self.time_label())
        self.legend(axes[0], len(keys))
        fig.tight_layout()
        self.save(fig, "attitude_command.png",
                  "Control acceleration the formation controller commands for each target (LVLH, µm/s²).")

    def _fig_commanded_plates(self, cmd, groups, keys):
        theta = np.degrees(np.asarray(cmd["theta_rad"], dtype=float))
        phi = np.degrees(np.asarray(cmd["phi_rad"], dtype=float))
        fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
        for s in keys:
            idx = groups[s]
            k = decimate_indices(len(idx))
            t = self.tx(self._time(cmd, idx[k]))
            axes[0].plot(t, theta[idx[k]], label=s, drawstyle="steps-post", **self.sty(s))
            p, tp = break_wraps(phi[idx[k]], 180.0, t)
            axes[1].plot(tp, p, label=s, drawstyle="steps-post", **self.sty(s))
        axes[0].set_ylabel("θ (deg)")
        axes[0].set_title("Commanded plate angle to the flow θ ([AERO] eq. 6), per target satellite")
        self._azimuth_axis(axes[1])
        axes[1].set_ylabel("φ (deg)")
        axes[1].set_title("Commanded plate azimuth about the flow φ")
        for ax in axes:
            ax.grid(True, alpha=0.5)
        axes[-1].set_xlabel(self.time_label())
        self.legend(axes[0], len(keys))
        fig.tight_layout()
        self.save(fig, "attitude_command.png",
                  "Plate attitude the formation controller commands each target at every controller step: the "
                  "plate's angle θ to the flow and its azimuth φ about it (deg, held until the next command).")

    # --- 10 formation control ([AERO] Figs. 9-14) -----------------------------------------------------------
    def _pair_groups(self, table):
        """{(chief_id, deputy_id): row indices in step order} of a table keyed by chief and deputy."""
        if not (table.has("chief_id") and table.has("deputy_id")):
            return {}
        table.columns["_pair"] = np.char.add(np.char.add(np.asarray(table["chief_id"]).astype(str), "\x1f"),
                                             np.asarray(table["deputy_id"]).astype(str))
        return {tuple(pk.split("\x1f", 1)): idx for pk, idx in group_by(table, "_pair").items()}

    def _formation_series(self, ft):
        """{(chief, deputy): dict of that pair's cs_formation_telemetry.csv arrays}, deputies in report order.
        Keys: t, sat (saturated flag), e (N,6 deviation), er, ev (its norms), rm, rd (measured and desired
        r_lvlh), u_cmd, u_alloc, df (control and true differential accelerations), theta_d, phi_d, theta_c,
        phi_c (rad). An array the table lacks is None."""
        groups = self._pair_groups(ft)
        vec = {}
        for name in ("r_measured_lvlh_m", "v_measured_lvlh_m_s", "r_desired_lvlh_m", "v_desired_lvlh_m_s",
                     "u_commanded_m_s2", "u_allocated_m_s2", "delta_f_true_m_s2"):
            vec[name] = ft.vec(name, 3) if ft.has_vec(name, 3) else None
        if ft.has_vec("deviation", 6):
            e_all = ft.vec("deviation", 6)
        elif all(vec[n] is not None for n in ("r_measured_lvlh_m", "v_measured_lvlh_m_s", "r_desired_lvlh_m",
                                               "v_desired_lvlh_m_s")):
            e_all = np.hstack([vec["r_measured_lvlh_m"] - vec["r_desired_lvlh_m"],
                               vec["v_measured_lvlh_m_s"] - vec["v_desired_lvlh_m_s"]])
        else:
            e_all = None
        sat = to_bool(ft["saturated"]) if ft.has("saturated") else None
        out = {}
        deputies = self._ordered(_ordered_unique(np.array([d for _, d in groups], dtype=str)) if groups else [])
        for pair in sorted(groups, key=lambda p: (deputies.index(p[1]), p[0])):
            idx = groups[pair]
            d = {"t": self._time(ft, idx), "sat": sat[idx] if sat is not None else None,
                 "e": e_all[idx] if e_all is not None else None}
            if d["e"] is not None:
                d["er"] = np.linalg.norm(d["e"][:, :3], axis=1)
                d["ev"] = np.linalg.norm(d["e"][:, 3:], axis=1)
            for key, name in (("rm", "r_measured_lvlh_m"), ("rd", "r_desired_lvlh_m"), ("u_cmd", "u_commanded_m_s2"),
                              ("u_alloc", "u_allocated_m_s2"), ("df", "delta_f_true_m_s2")):
                d[key] = vec[name][idx] if vec[name] is not None else None
            for key in ("theta_deputy_rad", "phi_deputy_rad", "theta_chief_rad", "phi_chief_rad"):
                short = key.replace("_deputy_rad", "_d").replace("_chief_rad", "_c")
                d[short] = np.asarray(ft[key], dtype=float)[idx] if ft.has(key) else None
            out[pair] = d
        return out

    def _formation_time(self, chiefs):
        """(divisor, unit, caption text) of the formation figures' time axis: orbits of the first chief with
        recorded states (period from its mean osculating semi-major axis), else hours."""
        for c in chiefs:
            if c in self.sat:
                d = self.sat[c]
                k = decimate_indices(len(d["t"]))
                period = orbital_period(d["r"][k], d["v"][k], self.mu)
                if math.isfinite(period) and period > 0:
                    return period, "orbits", "time in orbits of %s (T = %.4g min, from its mean osculating " \
                                             "semi-major axis)" % (c, period / 60.0)
        return 3600.0, "h", "time in hours (no chief state to take an orbital period from)"

    def ftx(self, t):
        return np.asarray(t, dtype=float) / self.f_div

    def f_time_label(self):
        return "time (%s)" % ("orbits of %s" % self.f_chiefs[0] if self.f_unit == "orbits" else self.f_unit)

    def f_label(self, pair):
        """A pair's legend entry: the deputy, or 'chief → deputy' when the pairs have several chiefs."""
        return pair[1] if len(self.f_chiefs) == 1 else "%s → %s" % pair

    def fig_formation(self, ft):
        series = self._formation_series(ft)
        if not series:
            self.note("cs_formation_telemetry.csv has no chief_id/deputy_id columns: formation figures left out")
            return
        self.f_chiefs = [str(c) for c in _ordered_unique(np.array([c for c, _ in series], dtype=str))]
        self.f_div, self.f_unit, self.f_time_text = self._formation_time(self.f_chiefs)
        for _, dep in series:
            self.color(dep)
        self.fig_formation_deviation(series)
        self.fig_formation_trajectory(series)
        self.fig_formation_control(series)
        self.fig_formation_plates(series)
        for pair, d in series.items():
            self.summary(self.formation_summary(pair, d))

    def formation_summary(self, pair, d):
        """One line per pair: when the convergence criterion holds for good, the final deviation norms, and how
        often the commanded control was saturated."""
        crit = "|e_r| < %g m and |e_v| < %g mm/s" % (CONVERGED_R_M, CONVERGED_V_M_S * 1e3)
        if d["e"] is None:
            text = "%s → %s: no deviation columns" % pair
        else:
            t_conv = converged_since(d["t"], d["er"], d["ev"])
            if t_conv is None:
                text = "%s → %s: not converged (%s not held at the end, t = %.6g s)" % (pair + (crit, d["t"][-1]))
            elif t_conv == d["t"][0]:
                text = "%s → %s: %s for good from the start (t = %.6g s)" % (pair + (crit, t_conv))
            else:
                text = "%s → %s: %s for good from %.4g %s (t = %.6g s)" % (
                    pair + (crit, t_conv / self.f_div, self.f_unit, t_conv))
            text += "; final |e_r| = %.3g m, |e_v| = %.3g mm/s" % (d["er"][-1], d["ev"][-1] * 1e3)
        if d["sat"] is None:
            text += "; no saturation flag"
        else:
            n_sat = int(np.count_nonzero(d["sat"]))
            text += "; saturated in %d of %d steps (%.1f %%)" % (n_sat, d["sat"].size, 100.0 * n_sat / d["sat"].size)
        return text + "."

    def _shade_saturated(self, ax, d):
        """Grey bands over the controller steps whose command was saturated (from the full series)."""
        if d["sat"] is None or not np.any(d["sat"]):
            return
        bars = [(self.ftx(a), self.ftx(b - a)) for a, b in flag_intervals(d["t"], d["sat"])]
        ax.broken_barh(bars, (0, 1), transform=ax.get_xaxis_transform(), facecolors="0.6", alpha=0.3, lw=0,
                       zorder=0)

    def fig_formation_deviation(self, series):
        """formation_deviation.png ([AERO] Figs. 9-10): e = x − x_d per LVLH axis and its norms on log axes with
        the convergence thresholds."""
        pairs = [p for p, d in series.items() if d["e"] is not None]
        if not pairs:
            self.note("cs_formation_telemetry.csv has no deviation (nor measured and desired states): "
                      "formation_deviation.png left out")
            return
        fv, uv = si_prefix(np.concatenate([series[p]["e"][:, 3:] for p in pairs]), "m/s")
        fig, axes = plt.subplots(4, 2, figsize=(13, 12.5), sharex=True)
        names = ["x, along-track", "y, orbit normal", "z, radial"]
        for p in pairs:
            d = series[p]
            k = decimate_indices(len(d["t"]))
            t = self.ftx(d["t"][k])
            st = self.sty(p[1])
            for j in range(3):
                axes[j, 0].plot(t, d["e"][k, j], label=self.f_label(p), **st)
                axes[j, 1].plot(t, d["e"][k, 3 + j] * fv, label=self.f_label(p), **st)
            axes[3, 0].semilogy(t, np.where(d["er"][k] > 0, d["er"][k], np.nan), label=self.f_label(p), **st)
            axes[3, 1].semilogy(t, np.where(d["ev"][k] > 0, d["ev"][k], np.nan), label=self.f_label(p), **st)
            t_conv = converged_since(d["t"], d["er"], d["ev"])
            if t_conv is not None and t_conv > d["t"][0]:
                for ax in axes[3]:
                    ax.axvline(self.ftx(t_conv), color=st["color"], ls=":", lw=1.2)
        for j, nm in enumerate(names):
            axes[j, 0].set_ylabel("e_%s (m)" % nm[0])
            axes[j, 0].set_title("position deviation e_%s" % nm)
            axes[j, 1].set_ylabel("ė_%s (%s)" % (nm[0], uv))
            axes[j, 1].set_title("velocity deviation ė_%s" % nm)
        axes[3, 0].axhline(CONVERGED_R_M, color="k", ls="--", lw=1.0, label="%g m" % CONVERGED_R_M)
        axes[3, 1].axhline(CONVERGED_V_M_S, color="k", ls="--", lw=1.0, label="%g mm/s" % (CONVERGED_V_M_S * 1e3))
        axes[3, 0].set_ylabel("|e_r| (m)")
        axes[3, 0].set_title("position deviation norm |e_r|")
        axes[3, 1].set_ylabel("|e_v| (m/s)")
        axes[3, 1].set_title("velocity deviation norm |e_v|")
        for ax in axes.flat:
            ax.grid(True, which="both" if ax.get_yscale() == "log" else "major", alpha=0.4)
        for ax in axes[3]:
            ax.set_xlabel(self.f_time_label())
            self.legend(ax, len(pairs) + 1, loc="upper right")
        fig.suptitle("Deviation from the desired relative motion e = x − x_d (chief's LVLH)")
        fig.tight_layout()
        self.save(fig, "formation_deviation.png",
                  "Deviation e = x − x_d of each deputy's measured relative state from the desired one, per "
                  "LVLH axis (m, %s), and its norms on log axes with the convergence criterion |e_r| < %g m, "
                  "|e_v| < %g mm/s (dashed; dotted verticals: from here on it holds); %s."
                  % (uv, CONVERGED_R_M, CONVERGED_V_M_S * 1e3, self.f_time_text))

    def fig_formation_trajectory(self, series):
        """formation_trajectory.png ([AERO] Figs. 11-12): measured (solid) and desired (dashed) relative
        trajectories in the chief's LVLH x–z and x–y planes."""
        pairs = [p for p, d in series.items() if d["rm"] is not None]
        if not pairs:
            self.note("cs_formation_telemetry.csv has no r_measured_lvlh_m columns: formation_trajectory.png "
                      "left out")
            return
        rmax = max(np.nanmax(np.abs(series[p][key])) for p in pairs for key in ("rm", "rd")
                   if series[p][key] is not None)
        scale, unit = (1e3, "km") if rmax > 5e3 else (1.0, "m")
        fig, axes = plt.subplots(1, 2, figsize=(13, 6.2))
        for p in pairs:
            d = series[p]
            col = self.color(p[1])
            k = decimate_indices(len(d["t"]))
            for key, ls, mfc in (("rm", "-", col), ("rd", "--", "none")):
                if d[key] is None:
                    continue
                r = d[key][k] / scale
                for ax, j in zip(axes, (2, 1)):
                    ax.plot(r[:, 0], r[:, j], color=col, ls=ls, lw=1.0,
                            label=self.f_label(p) if key == "rm" else None)
                    ax.plot(r[0, 0], r[0, j], "o", color=col, mfc=mfc, mec="k", ms=7)
                    ax.plot(r[-1, 0], r[-1, j], "s", color=col, mfc=mfc, mec="k", ms=7)
        for ax, lab in zip(axes, ("z, radial", "y, orbit normal")):
            ax.plot(0, 0, "+", color="k", ms=12, mew=2)
            ax.grid(True, alpha=0.5)
            ensure_span(ax, "x", 1.0 / scale)
            ensure_span(ax, "y", 1.0 / scale)
            self._equal_if_sensible(ax)
            ax.set_xlabel("x, along-track (%s)" % unit)
            ax.set_ylabel("%s (%s)" % (lab, unit))
        axes[0].set_title("In-plane: along-track x vs radial z")
        axes[1].set_title("Along-track x vs orbit normal y")
        h, lab = axes[0].get_legend_handles_labels()
        h += [Line2D([], [], color="k", ls="-"), Line2D([], [], color="k", ls="--"),
              Line2D([], [], ls="", marker="o", color="w", mec="k", ms=7),
              Line2D([], [], ls="", marker="s", color="w", mec="k", ms=7),
              Line2D([], [], ls="", marker="+", color="k", ms=12, mew=2)]
        lab += ["measured", "desired", "start", "end", "chief"]
        axes[1].legend(h, lab, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
        fig.suptitle("Relative trajectory in the chief's LVLH frame, measured and desired")
        fig.tight_layout()
        self.save(fig, "formation_trajectory.png",
                  "Each deputy's measured (solid) and desired (dashed) relative trajectory in the chief's LVLH "
                  "frame: along-track x vs radial z, and x vs orbit normal y (%s); circle = start, square = end "
                  "(hollow for the desired motion)." % unit)

    def fig_formation_control(self, series):
        """formation_control.png ([AERO] Fig. 13): u = −K e commanded, u realised by the plate allocation and
        the true differential aerodynamic acceleration, per LVLH axis, one row per deputy."""
        pairs = [p for p, d in series.items() if any(d[key] is not None for key in ("u_cmd", "u_alloc", "df"))]
        if not pairs:
            self.note("cs_formation_telemetry.csv has no control columns: formation_control.png left out")
            return
        data = [series[p][key] for p in pairs for key in ("u_cmd", "u_alloc", "df") if series[p][key] is not None]
        factor, unit = si_prefix(np.concatenate(data), "m/s²")
        lines = [("u_cmd", "u commanded (−K e)", dict(color="C0", ls="-", lw=1.2)),
                 ("u_alloc", "u allocated (plates, assumed ρ)", dict(color="C1", ls="--", lw=1.2)),
                 ("df", "Δf true (deputy − chief)", dict(color="C2", ls=":", lw=1.2))]
        n = len(pairs)
        fig, axes = plt.subplots(n, 3, figsize=(15, 2.7 * n + 1.3), sharex=True, squeeze=False)
        names = ["x, along-track", "y, orbit normal", "z, radial"]
        for row, p in enumerate(pairs):
            d = series[p]
            k = decimate_indices(len(d["t"]))
            t = self.ftx(d["t"][k])
            for j in range(3):
                ax = axes[row, j]
                self._shade_saturated(ax, d)
                for key, _, st in lines:
                    if d[key] is not None:
                        ax.plot(t, d[key][k, j] * factor, **st)
                ax.set_title("%s — %s" % (self.f_label(p), names[j]), fontsize="medium")
                ax.set_ylabel("u_%s (%s)" % (names[j][0], unit))
                ax.grid(True, alpha=0.5)
        for ax in axes[-1]:
            ax.set_xlabel(self.f_time_label())
        fig.tight_layout()
        used = [(lab, st) for key, lab, st in lines if any(series[p][key] is not None for p in pairs)]
        h = [Line2D([], [], **st) for _, st in used] + [matplotlib.patches.Patch(color="0.6", alpha=0.3)]
        fig.legend(h, [lab for lab, _ in used] + ["saturated"], loc="lower center", bbox_to_anchor=(0.5, 1.0),
                   ncol=len(h), fontsize="small")
        self.save(fig, "formation_control.png",
                  "Control acceleration per LVLH axis (%s): u = −K e commanded, u allocated (what the plates "
                  "realise with the controller's assumed density; equals u when feasible) and the true "
                  "differential aerodynamic acceleration deputy − chief; grey bands: saturated steps; %s."
                  % (unit, self.f_time_text))

    @staticmethod
    def _azimuth_axis(ax):
        """Whole-circle limits (−180…180° or 0…360°, whichever holds the lines) with ticks every 90°."""
        ys = [np.asarray(ln.get_ydata(), dtype=float) for ln in ax.lines]
        ys = np.concatenate([y[np.isfinite(y)] for y in ys]) if ys else np.zeros(0)
        if ys.size == 0:
            return
        for lo in (-180.0, 0.0):
            if ys.min() >= lo - 1e-9 and ys.max() <= lo + 360.0 + 1e-9:
                ax.set_ylim(lo, lo + 360.0)
                ax.set_yticks(np.arange(lo, lo + 361.0, 90.0))
                return

    def fig_formation_plates(self, series):
        """formation_plates.png ([AERO] Fig. 14): the plate angles θ (to the flow) and φ (azimuth about it) of
        deputy and chief the allocation asks for, in degrees."""
        panels = [("theta_d", "θ deputy"), ("theta_c", "θ chief"), ("phi_d", "φ deputy"), ("phi_c", "φ chief")]
        pairs = [p for p, d in series.items() if any(d[key] is not None for key, _ in panels)]
        if not pairs:
            self.note("cs_formation_telemetry.csv has no plate angles: formation_plates.png left out")
            return
        fig, axes = plt.subplots(2, 2, figsize=(13, 7.5), sharex=True)
        for p in pairs:
            d = series[p]
            k = decimate_indices(len(d["t"]))
            t = self.ftx(d["t"][k])
            for ax, (key, _) in zip(axes.flat, panels):
                if d[key] is None:
                    continue
                y, tt = np.degrees(d[key][k]), t
                if key.startswith("phi"):
                    y, tt = break_wraps(y, 180.0, t)
                ax.plot(tt, y, label=self.f_label(p), drawstyle="steps-post", **self.sty(p[1]))
        for ax, (key, lab) in zip(axes.flat, panels):
            if key.startswith("phi"):
                self._azimuth_axis(ax)
            ax.set_ylabel("%s (deg)" % lab)
            ax.set_title(("plate angle to the flow, " if key.startswith("theta") else "plate azimuth about the "
                          "flow, ") + lab)
            ax.grid(True, alpha=0.5)
        for ax in axes[1]:
            ax.set_xlabel(self.f_time_label())
        self.legend(axes[0, 0], len(pairs))
        fig.suptitle("Plate attitudes the allocation commands (per pair)")
        fig.tight_layout()
        self.save(fig, "formation_plates.png",
                  "Plate angles of deputy and chief from the allocation at each controller step: θ, the angle "
                  "between the plate and the flow, and φ, its azimuth about the flow (deg, held until the next "
                  "step; φ lines break where it wraps); %s." % self.f_time_text)

    # --- 9 index.html ---------------------------------------------------------------------------------------
    def write_index(self):
        e = html.escape
        info = self.info
        name = str(info.get("scenario_name") or os.path.basename(os.path.abspath(self.data_dir)))
        run_id = str(info.get("run_id") or "")
        steps = max(int(np.max(d["step"])) for d in self.sat.values()) + 1 if self.sat else 0
        facts = [("scenario", name), ("run id", run_id)]
        if info.get("epoch_utc"):
            facts.append(("epoch (UTC)", info["epoch_utc"]))
        facts.append(("satellites", "%d: %s" % (len(self.sat_ids), ", ".join(self.sat_ids))))
        pairs = info.get("pairs") or []
        if pairs:
            facts.append(("formation pairs", ", ".join("%s → %s" % (p[0], p[1]) for p in pairs if len(p) >= 2)))
        if info.get("step_s") is not None:
            facts.append(("step", "%g s" % float(info["step_s"])))
        facts.append(("steps recorded", "%d (t = %g … %g s)" % (steps, self.t_min, self.t_max)))
        if info.get("duration_s") is not None:
            d = float(info["duration_s"])
            facts.append(("duration", "%g s (%.3g h)" % (d, d / 3600.0)))
        facts.append(("μ", "%.10g m³/s²" % self.mu))
        facts.append(("Earth rotation", "%.10g rad/s, angle at epoch %.9g rad" % (self.we, self.theta0)))
        for col, lab in (("atmosphere_model", "atmosphere model"), ("magnetic_model", "magnetic model")):
            m = self._model_name(col)
            if m:
                facts.append((lab, m))
        if info.get("recording"):
            facts.append(("recording", info["recording"]))
        out = ["<!DOCTYPE html>", "<html lang=\"en\"><head><meta charset=\"utf-8\">",
               "<title>%s — %s</title>" % (e(name), e(run_id)),
               "<style>body{font-family:sans-serif;max-width:1500px;margin:1em auto;padding:0 1em;color:#222}"
               "table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;"
               "padding:3px 8px;text-align:left;vertical-align:top}th{background:#eee}"
               "figure{margin:1.5em 0}img{max-width:100%;border:1px solid #ddd}"
               "figcaption{margin-top:0.3em;font-style:italic}td.num{text-align:right}</style>",
               "</head><body>",
               "<h1>%s</h1>" % e(name),
               "<p>Run <code>%s</code></p>" % e(run_id),
               "<h2>Run facts</h2>", "<table>"]
        for k, v in facts:
            out.append("<tr><th>%s</th><td>%s</td></tr>" % (e(k), e(str(v))))
        out.append("</table>")
        counts = info.get("message_counts") or {}
        if counts:
            out += ["<h2>Messages per topic</h2>", "<table><tr><th>topic</th><th>messages</th>"
                    "<th>table</th></tr>"]
            for topic in sorted(counts):
                fn = topic.replace("/", "_") + ".csv"
                present = os.path.isfile(os.path.join(self.data_dir, fn))
                out.append("<tr><td><code>%s</code></td><td class=\"num\">%s</td><td>%s</td></tr>"
                           % (e(topic), e(str(counts[topic])), e(fn) if present else "—"))
            out.append("</table>")
        out += self._process_table()
        if self.summaries:
            out.append("<h2>Summary</h2><ul>")
            out += ["<li>%s</li>" % e(n) for n in self.summaries]
            out.append("</ul>")
        out.append("<h2>Figures</h2>")
        if self.figures:
            out.append("<ul>" + "".join("<li><a href=\"#%s\">%s</a></li>" % (e(f), e(f)) for f, _ in self.figures)
                       + "</ul>")
        for f, cap in self.figures:
            out.append("<figure id=\"%s\"><img src=\"%s\" alt=\"%s\"><figcaption>%s</figcaption></figure>"
                       % (e(f), e(f), e(f), e(cap)))
        out += self._event_table()
        if self.notes:
            out.append("<h2>Left out</h2><ul>")
            out += ["<li>%s</li>" % e(n) for n in self.notes]
            out.append("</ul>")
        out.append("</body></html>")
        path = os.path.join(self.out_dir, "index.html")
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(out) + "\n")
        print("wrote " + path)

    def _process_table(self):
        st = self.load("cs/process_status")
        if st is None or not st.has("name"):
            return []
        e = html.escape
        names = np.asarray(st["name"]).astype(str)
        cols = [c for c in ("role", "phase", "step", "t_s", "wall_s", "rhs_evaluations", "detail") if st.has(c)]
        out = ["<h2>Processes (last status)</h2>", "<table><tr><th>process</th>" +
               "".join("<th>%s</th>" % e(c) for c in cols) + "</tr>"]
        for nm in _ordered_unique(names):
            i = np.nonzero(names == nm)[0][-1]
            cells = []
            for c in cols:
                v = st[c][i]
                cells.append("%g" % v if isinstance(v, (float, np.floating)) else str(v))
            out.append("<tr><td>%s</td>%s</tr>" % (e(nm), "".join("<td>%s</td>" % e(c) for c in cells)))
        out.append("</table>")
        return out

    def _event_table(self, limit=500):
        ev = self.load("cs/event")
        if ev is None:
            return []
        e = html.escape
        cols = [c for c in ("t_s", "step", "source", "severity", "code", "message") if ev.has(c)]
        out = ["<h2>Events (%d%s)</h2>" % (ev.n, ", first %d shown" % limit if ev.n > limit else ""),
               "<table><tr>" + "".join("<th>%s</th>" % e(c) for c in cols) + "</tr>"]
        for i in range(min(ev.n, limit)):
            cells = []
            for c in cols:
                v = ev[c][i]
                cells.append("%g" % v if isinstance(v, (float, np.floating)) else str(v))
            out.append("<tr>" + "".join("<td>%s</td>" % e(c) for c in cells) + "</tr>")
        out.append("</table>")
        return out


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot the CSV tables of an exported run (constellation plot) into "
                                             "PNG figures and an index.html report.")
    ap.add_argument("data_dir", metavar="DATA_DIR", help="folder with run_info.json and cs_*.csv tables")
    ap.add_argument("--out", metavar="OUT_DIR", help="where to write the figures (default DATA_DIR/plots)")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.data_dir):
        print("plot_run: %s is not a directory" % args.data_dir, file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.data_dir, "plots")
    rep = Report(args.data_dir, out)
    try:
        rep.run()
    except SystemExit as ex:
        if isinstance(ex.code, str):
            print(ex.code, file=sys.stderr)
            return 1
        raise
    return 0


if __name__ == "__main__":
    sys.exit(main())
