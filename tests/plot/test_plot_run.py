"""Tests of tools/plot/plot_run.py: the pure helpers against closed forms, and the script end to end on a synthetic
data dir (a Kepler + J2-secular chief/deputy formation a few hundred metres apart, exponential density, dipole
field, cylindrical eclipse, ADCS telemetry with a mode change) laid out as `constellation plot` exports it."""

import csv
import html
import importlib.util
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

SOURCE_DIR = os.environ.get("CS_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCRIPT = os.path.join(SOURCE_DIR, "tools", "plot", "plot_run.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

spec = importlib.util.spec_from_file_location("plot_run", SCRIPT)
plot_run = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plot_run)

MU = 3.986004418e14
J2 = 1.08262668e-3
RE = 6378137.0
WE = 7.292115e-5
THETA0 = 1.7447   # rad, roughly GMST at 2012-01-01T00:00Z
WGS_A = 6378137.0
WGS_F = 1.0 / 298.257223563
WGS_E2 = WGS_F * (2 - WGS_F)


# ------------------------------------------------------------------------------------------------------------
# Independent reference implementations used by the tests
# ------------------------------------------------------------------------------------------------------------
def rot1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def coe_to_rv(a, e, i, raan, argp, nu, mu=MU):
    """Perifocal state rotated to ECI by R3(Ω) R1(i) R3(ω) (active rotations)."""
    p = a * (1 - e * e)
    r_pf = p / (1 + e * math.cos(nu)) * np.array([math.cos(nu), math.sin(nu), 0.0])
    v_pf = math.sqrt(mu / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])
    q = rot3(raan) @ rot1(i) @ rot3(argp)
    return q @ r_pf, q @ v_pf


def geodetic_to_ecef(lat, lon, h):
    n = WGS_A / math.sqrt(1 - WGS_E2 * math.sin(lat) ** 2)
    return np.array([(n + h) * math.cos(lat) * math.cos(lon), (n + h) * math.cos(lat) * math.sin(lon),
                     (n * (1 - WGS_E2) + h) * math.sin(lat)])


def propagate_j2_secular(a, e, i, raan0, argp0, m0, t):
    """Kepler orbit whose Ω, ω, M drift at the J2 secular rates (Vallado eq. 9-41); t array -> (r, v) (N,3)."""
    n = math.sqrt(MU / a ** 3)
    p = a * (1 - e * e)
    k = n * J2 * (RE / p) ** 2
    ci = math.cos(i)
    raan = raan0 - 1.5 * k * ci * t
    argp = argp0 + 0.75 * k * (5 * ci * ci - 1) * t
    m = m0 + (n + 0.75 * k * math.sqrt(1 - e * e) * (3 * ci * ci - 1)) * t
    big_e = m.copy()
    for _ in range(30):
        big_e -= (big_e - e * np.sin(big_e) - m) / (1 - e * np.cos(big_e))
    nu = 2 * np.arctan2(math.sqrt(1 + e) * np.sin(big_e / 2), math.sqrt(1 - e) * np.cos(big_e / 2))
    r = np.empty((len(t), 3))
    v = np.empty((len(t), 3))
    for j in range(len(t)):
        r[j], v[j] = coe_to_rv(a, e, i, raan[j], argp[j], nu[j])
    return r, v


# ------------------------------------------------------------------------------------------------------------
# Synthetic data dir in the layout of `constellation plot`
# ------------------------------------------------------------------------------------------------------------
def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for row in rows:
            w.writerow([repr(float(x)) if isinstance(x, (float, np.floating)) else x for x in row])


def vec_header(name, n, unit=None):
    return ["%s[%d]%s" % (name, j, " (%s)" % unit if unit else "") for j in range(n)]


def make_data_dir(path, step_s=10.0, orbits=2.0, with_adcs=True, with_relative=True, legacy_command=False):
    os.makedirs(path, exist_ok=True)
    a = RE + 400e3
    period = 2 * math.pi * math.sqrt(a ** 3 / MU)
    steps = int(orbits * period / step_s) + 1
    t = np.arange(steps) * step_s
    i = math.radians(51.6)
    sats = {
        "chief": propagate_j2_secular(a, 0.001, i, math.radians(30), math.radians(40), 0.0, t),
        # a few hundred metres: ~200 m radial/400 m along-track ellipse, ~130 m cross-track, 300 m behind
        "deputy": propagate_j2_secular(a, 0.001 + 3e-5, i + 2e-5, math.radians(30), math.radians(40),
                                       -300.0 / a, t),
    }
    log0 = 1_700_000_000_000_000_000
    counts = {}

    rows = []
    for s, (r, v) in sats.items():
        for k in range(steps):
            rows.append([log0 + k * 1000, s, k, t[k], *r[k], *v[k], 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0011, 12.0])
    rows.sort(key=lambda x: (x[2], x[1]))
    write_csv(os.path.join(path, "cs_satellite_state.csv"),
              ["log_time_ns", "sat_id", "step", "t_s (s)"] + vec_header("r_eci_m", 3, "m") +
              vec_header("v_eci_m_s", 3, "m/s") + vec_header("q_body_to_eci", 4) +
              vec_header("omega_body_rad_s", 3, "rad/s") + ["mass_kg (kg)"], rows)
    counts["cs/satellite_state"] = len(rows)

    rows = []
    rho0, h0, hs = 3.725e-12, 400e3, 58.515e3
    m_hat = rot1(math.radians(10)) @ np.array([0.0, 0.0, -1.0])
    b0 = 3.0e-5
    sun = np.array([0.9, 0.4, 0.17])
    sun /= np.linalg.norm(sun)
    for s, (r, v) in sats.items():
        for k in range(steps):
            rk = r[k]
            rn = np.linalg.norm(rk)
            h = rn - RE
            rho = rho0 * math.exp(-(h - h0) / hs)
            rh = rk / rn
            b = b0 * (RE / rn) ** 3 * (3 * np.dot(m_hat, rh) * rh - m_hat)
            proj = np.dot(rk, sun)
            ecl = 1 if proj < 0 and np.linalg.norm(rk - proj * sun) < RE else 0
            rows.append([log0 + k * 1000 + 1, s, k, t[k], rho, hs, h, *b, *sun, ecl])
    write_csv(os.path.join(path, "cs_environment_sample.csv"),
              ["log_time_ns", "sat_id", "step", "t_s (s)", "density_kg_m3 (kg/m^3)",
               "density_scale_height_m (m)", "altitude_m (m)"] + vec_header("b_eci_T", 3, "T") +
              vec_header("sun_dir_eci", 3) + ["in_eclipse"], rows)
    counts["cs/environment_sample"] = len(rows)

    write_csv(os.path.join(path, "cs_environment_model.csv"),
              ["log_time_ns", "run_id", "epoch_jd_utc", "mu_m3_s2 (m^3/s^2)", "j2", "r_e_m (m)", "j2_enabled",
               "earth_rotation_rad_s (rad/s)", "earth_angle_at_epoch_rad (rad)", "atmosphere_corotates",
               "atmosphere_model", "constant_density_kg_m3", "magnetic_model", "dipole_g10_nT", "dipole_g11_nT",
               "dipole_h11_nT", "f107_sfu", "f107_avg_sfu", "kp"],
              [[log0, "run-1", 2455927.5, MU, J2, RE, 1, WE, THETA0, 1, "exponential", 0.0, "tilted-dipole",
                -29350.0, -1410.3, 4545.5, 150.0, 150.0, 3.0]])
    counts["cs/environment_model"] = 1

    if with_relative:
        rows = []
        rc, vc = sats["chief"]
        rd, vd = sats["deputy"]
        r_l, v_l = plot_run.relative_lvlh(rc, vc, rd, vd)
        for k in range(steps):
            rows.append([log0 + k * 1000 + 2, "chief", "deputy", k, t[k], *r_l[k], *v_l[k]])
        write_csv(os.path.join(path, "cs_relative_state.csv"),
                  ["log_time_ns", "chief_id", "deputy_id", "step", "t_s (s)"] + vec_header("r_lvlh_m", 3, "m") +
                  vec_header("v_lvlh_m_s", 3, "m/s"), rows)
        counts["cs/relative_state"] = len(rows)

    if with_adcs:
        rows = []
        switch = steps // 2
        for n_sat, s in enumerate(sats):
            for k in range(steps):
                tk = t[k] + 400.0 * n_sat   # satellites differ, so both lines show
                att = [1e-3 * math.exp(-tk / 2000) * math.sin(tk / 300 + j) for j in range(3)]
                rate = [1e-5 * math.exp(-tk / 2000) * math.cos(tk / 300 + j) for j in range(3)]
                failed = s == "deputy" and k >= switch
                nw = 3 if failed else 4
                mom = [0.01 * math.sin(tk / 1000 + j) + 0.002 * j for j in range(nw)]
                tq = [1e-5 * math.cos(tk / 1000 + j) for j in range(nw)]
                fr = [2e-6 * (1 + j) for j in range(nw)]
                pad = [""] * (4 - nw)
                dip = [0.1 * math.sin(tk / 500 + j) for j in range(3)]
                mode = "3-wheel" if failed else "4-wheel"
                rows.append([log0 + k * 1000 + 3, s, k, t[k], *att, *rate, *mom, *pad, *tq, *pad, *fr, *pad, *dip,
                             mode])
        write_csv(os.path.join(path, "cs_adcs_telemetry.csv"),
                  ["log_time_ns", "sat_id", "step", "t_s (s)"] + vec_header("attitude_error_rad", 3, "rad") +
                  vec_header("rate_error_rad_s", 3, "rad/s") + vec_header("wheel_momentum_Nms", 4, "N*m*s") +
                  vec_header("wheel_torque_Nm", 4, "N*m") + vec_header("friction_estimate_Nm", 4, "N*m") +
                  vec_header("dipole_Am2", 3, "A*m^2") + ["mode"], rows)
        counts["cs/adcs_telemetry"] = len(rows)

    if with_adcs:   # the formation controller's commands travel with the attitude subsystem
        if legacy_command:   # older recordings: the control acceleration instead of the plate angles
            tail = [[2e-6 * math.sin(tk / 900), 0.0, -1e-6 * math.cos(tk / 900)] for tk in t]
            tail_header = vec_header("u_commanded_m_s2", 3, "m/s^2")
        else:
            tail = [[0.8 + 0.3 * math.sin(tk / 900), math.atan2(math.sin(tk / 400), math.cos(tk / 400))]
                    for tk in t]
            tail_header = ["theta_rad (rad)", "phi_rad (rad)"]
        rows = [[log0 + k * 1000 + 4, "deputy", "chief", k, t[k], 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, *tail[k]]
                for k in range(steps)]
        write_csv(os.path.join(path, "cs_attitude_command.csv"),
                  ["log_time_ns", "target_sat_id", "source_sat_id", "step", "t_s (s)"] +
                  vec_header("plate_normal_lvlh", 3) + vec_header("q_body_to_lvlh", 4) + tail_header, rows)
        counts["cs/attitude_command"] = len(rows)

    write_csv(os.path.join(path, "cs_process_status.csv"),
              ["log_time_ns", "name", "role", "phase", "run_id", "step", "t_s (s)", "wall_s (s)", "detail"],
              [[log0, "satellite/chief", "ROLE_SATELLITE", "PROC_RUNNING", "run-1", 10, 100.0, 0.5, ""],
               [log0 + 9, "satellite/chief", "ROLE_SATELLITE", "PROC_FINISHED", "run-1", steps, t[-1], 4.0, ""],
               [log0 + 9, "supervisor", "ROLE_SUPERVISOR", "PROC_FINISHED", "run-1", steps, t[-1], 4.1, "done"]])
    counts["cs/process_status"] = 3

    write_csv(os.path.join(path, "cs_event.csv"),
              ["log_time_ns", "source", "step", "t_s (s)", "severity", "code", "message"],
              [[log0, "supervisor", 0, 0.0, "SEVERITY_INFO", "run_started", "run started, 2 satellites"],
               [log0 + 5, "satellite/deputy", steps // 2, t[steps // 2], "SEVERITY_WARNING", "mode_change",
                "wheel 4 off <b>, now 3-wheel"]])
    counts["cs/event"] = 2

    info = {"scenario_name": "synthetic-pair", "run_id": "run-1", "epoch_utc": "2012-01-01T00:00:00Z",
            "step_s": step_s, "duration_s": float(t[-1]), "satellites": ["chief", "deputy"],
            "pairs": [["chief", "deputy"]], "mu_m3_s2": MU, "earth_rotation_rad_s": WE,
            "earth_angle_at_epoch_rad": THETA0, "recording": "results/x/recording.mcap",
            "message_counts": counts}
    with open(os.path.join(path, "run_info.json"), "w") as f:
        json.dump(info, f, indent=1)
    return path


# A converging formation: deputy j's deviation norm decays as |e_r| = E0 exp(−t/τ) (plus an optional Gaussian bump
# that breaks the criterion once more after the first crossing), |e_v| = ratio · 1e-3 |e_r| / 1 m; the controller
# saturates for t < t_sat.
FORMATION_E0_M = 100.0


def formation_deputy(name, tau_s, ratio=0.5, t_sat_s=260.0, bump=None):
    return {"name": name, "tau": tau_s, "ratio": ratio, "t_sat": t_sat_s, "bump": bump}


def formation_norms(dep, t):
    er = FORMATION_E0_M * np.exp(-t / dep["tau"])
    if dep["bump"] is not None:
        t_b, amp, width = dep["bump"]
        er = er + amp * np.exp(-0.5 * ((t - t_b) / width) ** 2)
    return er, dep["ratio"] * 1e-3 * er


def write_formation_table(path, deputies, chief="chief", step_s=10.0, orbits=2.0):
    """cs_formation_telemetry.csv, one row per 10-s controller step per deputy, as the chief's controller
    publishes it (idl/FormationTelemetry.idl); returns the sample times."""
    period = 2 * math.pi * math.sqrt((RE + 400e3) ** 3 / MU)
    steps = int(orbits * period / step_s) + 1
    t = np.arange(steps) * step_s
    n = 2 * math.pi / period
    rows = []
    for j, dep in enumerate(deputies):
        er, ev = formation_norms(dep, t)
        w = t / (700.0 + 100 * j)
        e_r = er[:, None] * np.stack([0.8 * np.cos(w), np.full_like(w, 0.6), 0.8 * np.sin(w)], axis=1)
        e_v = ev[:, None] * np.stack([-0.8 * np.sin(w), np.full_like(w, 0.6), 0.8 * np.cos(w)], axis=1)
        amp = 100.0 * (j + 1)
        r_d = np.stack([2 * amp * np.cos(n * t), 0.1 * amp * np.sin(n * t), amp * np.sin(n * t)], axis=1)
        v_d = np.stack([-2 * amp * n * np.sin(n * t), 0.1 * amp * n * np.cos(n * t), amp * n * np.cos(n * t)],
                       axis=1)
        u = -2e-8 * e_r - 2e-5 * e_v
        sat = t < dep["t_sat"]
        u_alloc = np.where(sat[:, None], np.clip(u, -5e-7, 5e-7), u)
        df = u_alloc + 2e-8 * np.sin(t / 300.0)[:, None]
        th_d = np.radians(45.0 + 30.0 * np.sin(t / 700.0))
        ph_d = np.arctan2(np.sin(t / 500.0 + j), np.cos(t / 500.0 + j))
        th_c = np.radians(60.0 + 10.0 * np.cos(t / 900.0))
        ph_c = np.arctan2(-np.sin(t / 500.0 + j), -np.cos(t / 500.0 + j))
        for k in range(steps):
            rows.append([1_700_000_000_000_000_000 + k * 1000 + 5 + j, chief, dep["name"], k, t[k],
                         *(r_d[k] + e_r[k]), *(v_d[k] + e_v[k]), *r_d[k], *v_d[k], *e_r[k], *e_v[k], *u[k],
                         *u_alloc[k], *df[k], th_d[k], ph_d[k], th_c[k], ph_c[k], int(sat[k])])
    rows.sort(key=lambda x: (x[3], x[2]))
    write_csv(os.path.join(path, "cs_formation_telemetry.csv"),
              ["log_time_ns", "chief_id", "deputy_id", "step", "t_s (s)"] +
              vec_header("r_measured_lvlh_m", 3, "m") + vec_header("v_measured_lvlh_m_s", 3, "m/s") +
              vec_header("r_desired_lvlh_m", 3, "m") + vec_header("v_desired_lvlh_m_s", 3, "m/s") +
              vec_header("deviation", 6) + vec_header("u_commanded_m_s2", 3, "m/s^2") +
              vec_header("u_allocated_m_s2", 3, "m/s^2") + vec_header("delta_f_true_m_s2", 3, "m/s^2") +
              ["theta_deputy_rad (rad)", "phi_deputy_rad (rad)", "theta_chief_rad (rad)", "phi_chief_rad (rad)",
               "saturated"], rows)
    return t


def run_script(data_dir, out_dir):
    return subprocess.run([PYTHON, SCRIPT, data_dir, "--out", out_dir], capture_output=True, text=True,
                          timeout=300, env=dict(os.environ, MPLBACKEND="Agg"))


BASE_FIGURES = {"ground_track.png", "altitude.png", "orbital_elements.png", "density.png", "magnetic_field.png",
                "eclipse.png", "relative_lvlh.png"}
ADCS_FIGURES = {"attitude_errors.png", "wheel_momenta.png", "wheel_torques.png", "friction_estimates.png",
                "dipole.png", "attitude_command.png"}
FORMATION_FIGURES = {"formation_deviation.png", "formation_trajectory.png", "formation_control.png",
                     "formation_plates.png"}


# ------------------------------------------------------------------------------------------------------------
# Helpers against closed forms
# ------------------------------------------------------------------------------------------------------------
class HelperTest(unittest.TestCase):
    def assertRel(self, got, want, rel=1e-9, msg=""):
        self.assertLessEqual(abs(got - want), rel * max(abs(want), 1e-300), "%s: %r vs %r" % (msg, got, want))

    def test_elements_of_known_orbit(self):
        want = dict(a_m=7.2e6, e=0.1, i_rad=math.radians(51.6), raan_rad=math.radians(30.0),
                    argp_rad=math.radians(45.0), nu_rad=math.radians(60.0))
        r, v = coe_to_rv(want["a_m"], want["e"], want["i_rad"], want["raan_rad"], want["argp_rad"], want["nu_rad"])
        el = plot_run.orbital_elements(r, v, MU)
        for k, w in want.items():
            self.assertRel(el[k], w, 1e-9, k)
        self.assertRel(el["u_rad"], want["argp_rad"] + want["nu_rad"], 1e-9, "u")

    def test_elements_retrograde_and_vectorised(self):
        # angles beyond 180 deg and a retrograde orbit, several at once
        cases = [(8.0e6, 0.3, math.radians(98.0), math.radians(250.0), math.radians(300.0), math.radians(200.0)),
                 (4.2164e7, 0.01, math.radians(5.0), math.radians(100.0), math.radians(190.0), math.radians(10.0))]
        rv = [coe_to_rv(*c) for c in cases]
        el = plot_run.orbital_elements(np.array([x[0] for x in rv]), np.array([x[1] for x in rv]), MU)
        for j, c in enumerate(cases):
            for k, w in zip(("a_m", "e", "i_rad", "raan_rad", "argp_rad", "nu_rad"), c):
                self.assertRel(el[k][j], w, 1e-9, "%s case %d" % (k, j))

    def test_elements_vallado_example_2_5(self):
        # Vallado, Fundamentals of Astrodynamics, example 2-5 (rounded published values)
        r = np.array([6524.834, 6862.875, 6448.296]) * 1e3
        v = np.array([4.901327, 5.533756, -1.976341]) * 1e3
        el = plot_run.orbital_elements(r, v, 398600.4418e9)
        self.assertAlmostEqual(el["a_m"] / 1e3, 36127.343, delta=0.01)
        self.assertAlmostEqual(el["e"], 0.832853, delta=1e-6)
        self.assertAlmostEqual(math.degrees(el["i_rad"]), 87.870, delta=1e-3)
        self.assertAlmostEqual(math.degrees(el["raan_rad"]), 227.89, delta=1e-2)
        self.assertAlmostEqual(math.degrees(el["argp_rad"]), 53.38, delta=1e-2)
        self.assertAlmostEqual(math.degrees(el["nu_rad"]), 92.335, delta=1e-3)

    def test_geodetic_equator_400km(self):
        lat, lon, h = plot_run.geodetic(np.array([WGS_A + 400e3, 0.0, 0.0]))
        self.assertAlmostEqual(lat, 0.0, delta=1e-15)
        self.assertAlmostEqual(lon, 0.0, delta=1e-15)
        self.assertAlmostEqual(h, 400e3, delta=1e-6)

    def test_geodetic_45deg(self):
        lat0, lon0, h0 = math.radians(45.0), math.radians(-120.0), 400e3
        r = geodetic_to_ecef(lat0, lon0, h0)
        lat, lon, h = plot_run.geodetic(r)
        self.assertAlmostEqual(lat, lat0, delta=1e-12)
        self.assertAlmostEqual(lon, lon0, delta=1e-12)
        self.assertAlmostEqual(h, h0, delta=1e-6)
        # the geodetic latitude differs from the geocentric one by ~0.19 deg at 45 deg
        self.assertGreater(lat - math.atan2(r[2], math.hypot(r[0], r[1])), math.radians(0.15))

    def test_geodetic_pole_and_batch(self):
        pts = np.array([geodetic_to_ecef(math.radians(la), math.radians(lo), hh)
                        for la, lo, hh in [(90.0, 0.0, 550e3), (-60.0, 170.0, 0.0), (10.0, 45.0, 35786e3)]])
        lat, lon, h = plot_run.geodetic(pts)
        np.testing.assert_allclose(np.degrees(lat), [90.0, -60.0, 10.0], atol=1e-10)
        np.testing.assert_allclose(h, [550e3, 0.0, 35786e3], atol=1e-5)
        self.assertAlmostEqual(math.degrees(lon[1]), 170.0, delta=1e-10)

    def test_eci_to_ecef(self):
        r = plot_run.eci_to_ecef(np.array([7e6, 0.0, 1e6]), math.pi / 2)
        np.testing.assert_allclose(r, [0.0, -7e6, 1e6], atol=1e-6)

    def test_lvlh_radial_offset(self):
        rn = 6.778e6
        n = math.sqrt(MU / rn ** 3)
        rc, vc = np.array([rn, 0.0, 0.0]), np.array([0.0, n * rn, 0.0])
        r_l, v_l = plot_run.relative_lvlh(rc, vc, rc + [100.0, 0.0, 0.0], vc)
        np.testing.assert_allclose(r_l, [0.0, 0.0, 100.0], atol=1e-9)
        # same inertial velocity seen from the rotating frame: v = −ω × r = (−100 n, 0, 0)
        np.testing.assert_allclose(v_l, [-100.0 * n, 0.0, 0.0], atol=1e-12)

    def test_lvlh_along_track_and_cross_track(self):
        rn, delta = 6.778e6, 1e-4
        n = math.sqrt(MU / rn ** 3)
        # inclined chief: orientation must not matter
        q = rot3(0.7) @ rot1(0.9)
        rc, vc = q @ np.array([rn, 0.0, 0.0]), q @ np.array([0.0, n * rn, 0.0])
        rd = q @ (rn * np.array([math.cos(delta), math.sin(delta), 0.0]))
        vd = q @ (n * rn * np.array([-math.sin(delta), math.cos(delta), 0.0]))
        r_l, v_l = plot_run.relative_lvlh(rc, vc, rd, vd)
        np.testing.assert_allclose(r_l, [rn * math.sin(delta), 0.0, rn * (math.cos(delta) - 1)], atol=1e-7)
        np.testing.assert_allclose(v_l, [0.0, 0.0, 0.0], atol=1e-9)   # co-orbiting: at rest in LVLH
        r_l, _ = plot_run.relative_lvlh(rc, vc, rc + q @ np.array([0.0, 0.0, 50.0]), vc)
        np.testing.assert_allclose(r_l, [0.0, 50.0, 0.0], atol=1e-9)  # along the angular momentum: +y

    def test_decimate_and_wrap(self):
        idx = plot_run.decimate_indices(1_000_001)
        self.assertLessEqual(len(idx), plot_run.MAX_POINTS + 1)
        self.assertEqual(idx[0], 0)
        self.assertEqual(idx[-1], 1_000_000)
        self.assertEqual(len(plot_run.decimate_indices(100)), 100)
        lon, lat = plot_run.break_wraps(np.array([170.0, 179.0, -179.0, -170.0]), 180.0, np.array([1, 2, 3, 4.0]))
        self.assertEqual(len(lon), 5)
        self.assertTrue(math.isnan(lon[2]) and math.isnan(lat[2]))

    def test_orbital_period(self):
        a = 7.2e6
        want = 2 * math.pi * math.sqrt(a ** 3 / MU)
        rv = [coe_to_rv(a, 0.1, math.radians(51.6), 0.3, 0.5, math.radians(nu)) for nu in range(0, 360, 15)]
        r, v = np.array([x[0] for x in rv]), np.array([x[1] for x in rv])
        self.assertRel(plot_run.orbital_period(r, v, MU), want, 1e-9, "elliptic, along the orbit")
        self.assertRel(plot_run.orbital_period(r[3], v[3], MU), want, 1e-9, "single state")
        self.assertTrue(math.isnan(plot_run.orbital_period(r[:1], 2 * v[:1], MU)))   # hyperbolic: no period
        self.assertTrue(math.isnan(plot_run.orbital_period(np.zeros((0, 3)), np.zeros((0, 3)), MU)))

    def test_flag_intervals(self):
        t = np.arange(6) * 10.0
        self.assertEqual(plot_run.flag_intervals(t, [0, 1, 1, 0, 1, 1]), [(10.0, 30.0), (40.0, 60.0)])
        self.assertEqual(plot_run.flag_intervals(t, [1, 0, 0, 0, 0, 0]), [(0.0, 10.0)])
        self.assertEqual(plot_run.flag_intervals(t, np.zeros(6, bool)), [])
        self.assertEqual(plot_run.flag_intervals([], []), [])

    def test_converged_since(self):
        t = np.arange(10) * 10.0
        er = np.array([5, 3, 0.5, 0.4, 2, 0.5, 0.3, 0.2, 0.1, 0.1])
        ev = np.full(10, 1e-4)
        self.assertEqual(plot_run.converged_since(t, er, ev), 50.0)      # for good: after the relapse at 40 s
        ev2 = ev.copy()
        ev2[7] = 1e-3                                                    # the limits are strict
        self.assertEqual(plot_run.converged_since(t, er, ev2), 80.0)
        er2 = er.copy()
        er2[6] = np.nan                                                  # a missing sample is no proof
        self.assertEqual(plot_run.converged_since(t, er2, ev), 70.0)
        self.assertIsNone(plot_run.converged_since(t, np.append(er[:-1], 1.5), ev))
        self.assertEqual(plot_run.converged_since(t, np.full(10, 0.9), ev), 0.0)
        self.assertEqual(plot_run.converged_since(t, er * 10, ev, tol_r=10.0), 50.0)
        self.assertIsNone(plot_run.converged_since([], [], []))

    def test_read_table_units_empty_cells_quotes(self):
        d = tempfile.mkdtemp()
        try:
            p = os.path.join(d, "t.csv")
            with open(p, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["log_time_ns", "sat_id", "t_s (s)", "w[0] (N*m*s)", "w[1] (N*m*s)", "message"])
                w.writerow([1, "a", 0.5, 1.0, 2.0, "plain"])
                w.writerow([2, "b", 1.5, 3.0, "", "with, comma"])
            old = plot_run.CHUNK_ROWS, plot_run.FAST_PATH_MIN_BYTES
            plot_run.CHUNK_ROWS = 1            # exercise the chunked conversion
            plot_run.FAST_PATH_MIN_BYTES = 0   # and the np.loadtxt attempt (which must decline this table)
            try:
                t = plot_run.read_table(p)
            finally:
                plot_run.CHUNK_ROWS, plot_run.FAST_PATH_MIN_BYTES = old
            self.assertEqual(t.n, 2)
            np.testing.assert_array_equal(t["t_s"], [0.5, 1.5])
            self.assertEqual(t.indices("w"), [0, 1])
            self.assertTrue(math.isnan(t.vec("w")[1, 1]))
            self.assertEqual(list(t["sat_id"]), ["a", "b"])
            self.assertEqual(t["message"][1], "with, comma")
        finally:
            shutil.rmtree(d)

    def test_read_table_fast_path_equals_csv_path(self):
        d = make_data_dir(tempfile.mkdtemp(), orbits=0.1, with_adcs=False)
        try:
            p = os.path.join(d, "cs_satellite_state.csv")
            want = {"sat_id", "step", "t_s", "r_eci_m"}
            old = plot_run.FAST_PATH_MIN_BYTES
            try:
                plot_run.FAST_PATH_MIN_BYTES = 0
                fast = plot_run.read_table(p, want)
                plot_run.FAST_PATH_MIN_BYTES = 1 << 62
                slow = plot_run.read_table(p, want)
            finally:
                plot_run.FAST_PATH_MIN_BYTES = old
            self.assertEqual(set(fast.columns), {"sat_id", "step", "t_s", "r_eci_m[0]", "r_eci_m[1]", "r_eci_m[2]"})
            self.assertEqual(set(fast.columns), set(slow.columns))
            self.assertEqual(fast.n, slow.n)
            for k in fast.columns:
                np.testing.assert_array_equal(fast[k], slow[k], k)
        finally:
            shutil.rmtree(d)


# ------------------------------------------------------------------------------------------------------------
# The script end to end
# ------------------------------------------------------------------------------------------------------------
class ScriptTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_run_test_")

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("CS_KEEP_PLOT_TEST"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def check_report(self, out_dir, expected, absent, proc):
        self.assertEqual(proc.returncode, 0, proc.stderr)
        pngs = {f for f in os.listdir(out_dir) if f.endswith(".png")}
        self.assertTrue(expected <= pngs, "missing: %s" % (expected - pngs))
        self.assertFalse(absent & pngs, "should be left out: %s" % (absent & pngs))
        for f in pngs:
            p = os.path.join(out_dir, f)
            self.assertGreater(os.path.getsize(p), 5000, f)
            with open(p, "rb") as fh:
                self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n", f)
        index = os.path.join(out_dir, "index.html")
        self.assertGreater(os.path.getsize(index), 0)
        with open(index, encoding="utf-8") as fh:
            text = fh.read()
        self.assertEqual(set(re.findall(r'<img src="([^"]+)"', text)), pngs)
        self.assertIn("synthetic-pair", text)
        self.assertIn("run-1", text)
        self.assertIn("cs/satellite_state", text)
        self.assertNotRegex(text, r'(src|href)="(https?:)?//')   # self-contained
        self.assertNotIn("<b>", text)                            # event text escaped
        written = [ln for ln in proc.stdout.splitlines() if ln.startswith("wrote ")]
        self.assertEqual(len(written), len(pngs) + 1, proc.stdout)
        return text

    def test_full_data_dir(self):
        data = make_data_dir(os.path.join(self.tmp, "full"))
        out = os.path.join(self.tmp, "full_out")
        proc = run_script(data, out)
        # no formation telemetry: no formation figures and no summary, and the report says why
        text = self.check_report(out, BASE_FIGURES | ADCS_FIGURES, FORMATION_FIGURES, proc)
        self.assertNotIn("summary:", proc.stdout)
        self.assertNotIn("<h2>Summary</h2>", text)
        self.assertIn("no cs_formation_telemetry.csv", text)
        self.assertIn("plate&#x27;s angle θ", text)   # attitude_command.png from the plate angles
        self.assertIn("3-wheel", text)   # mode change named in the captions
        self.assertIn("mode_change", text)
        self.assertIn("PROC_FINISHED", text)   # last status per process
        self.assertNotIn("PROC_RUNNING", text)

    def test_missing_optional_tables(self):
        data = make_data_dir(os.path.join(self.tmp, "reduced"), with_adcs=False, with_relative=False)
        os.remove(os.path.join(data, "cs_event.csv"))
        out = os.path.join(self.tmp, "reduced_out")
        proc = run_script(data, out)
        # relative_lvlh.png still made: computed from the ECI states of the pair
        text = self.check_report(out, BASE_FIGURES, ADCS_FIGURES | FORMATION_FIGURES, proc)
        self.assertIn("ECI states", text)
        self.assertNotIn("attitude_errors", text)

    def test_relative_from_eci_matches_table(self):
        # the relative state the script derives from ECI equals the one the table carries (same helper used to
        # write it, so this checks the pairing of steps), and the formation is a few hundred metres wide
        data = make_data_dir(os.path.join(self.tmp, "rel"), orbits=0.5, with_adcs=False)
        t = plot_run.read_table(os.path.join(data, "cs_relative_state.csv"))
        r = t.vec("r_lvlh_m", 3)
        dist = np.linalg.norm(r, axis=1)
        self.assertGreater(dist.min(), 100.0)
        self.assertLess(dist.max(), 1500.0)
        st = plot_run.read_table(os.path.join(data, "cs_satellite_state.csv"))
        g = plot_run.group_by(st, "sat_id")
        rc, vc = st.vec("r_eci_m", 3)[g["chief"]], st.vec("v_eci_m_s", 3)[g["chief"]]
        rd, vd = st.vec("r_eci_m", 3)[g["deputy"]], st.vec("v_eci_m_s", 3)[g["deputy"]]
        r_l, _ = plot_run.relative_lvlh(rc, vc, rd, vd)
        np.testing.assert_allclose(r_l, r, atol=1e-6)

    # --- formation telemetry ---
    SUMMARY = re.compile(r"^(\S+) → (\S+): \|e_r\| < 1 m and \|e_v\| < 1 mm/s for good from ([0-9.]+) (orbits|h) "
                         r"\(t = ([0-9.e+]+) s\); final \|e_r\| = (\S+) m, \|e_v\| = (\S+) mm/s; "
                         r"saturated in (\d+) of (\d+) steps \(([0-9.]+) %\)\.$")

    def summaries(self, proc, text):
        """The summary lines printed, each also in index.html."""
        lines = [ln[len("summary: "):] for ln in proc.stdout.splitlines() if ln.startswith("summary: ")]
        self.assertIn("<h2>Summary</h2>", text)
        for ln in lines:
            self.assertIn("<li>%s</li>" % html.escape(ln), text)
        return lines

    def check_converged(self, line, chief, dep, t, t_conv, divisor, unit):
        m = self.SUMMARY.match(line)
        self.assertIsNotNone(m, line)
        self.assertEqual(m.group(1), chief)
        self.assertEqual(m.group(2), dep["name"])
        self.assertEqual(m.group(4), unit)
        self.assertAlmostEqual(float(m.group(5)), t_conv, delta=1e-6, msg=line)
        self.assertAlmostEqual(float(m.group(3)), t_conv / divisor, delta=1e-3 * t_conv / divisor, msg=line)
        er, ev = formation_norms(dep, t)
        self.assertAlmostEqual(float(m.group(6)), er[-1], delta=0.01 * er[-1], msg=line)
        self.assertAlmostEqual(float(m.group(7)), ev[-1] * 1e3, delta=0.01 * ev[-1] * 1e3, msg=line)
        n_sat = int(math.ceil(dep["t_sat"] / 10.0))
        self.assertEqual(int(m.group(8)), n_sat)
        self.assertEqual(int(m.group(9)), len(t))
        self.assertAlmostEqual(float(m.group(10)), 100.0 * n_sat / len(t), delta=0.051)

    @staticmethod
    def first_crossing(dep, step_s=10.0):
        """First sample after which the monotone decay E0 exp(−t/τ) keeps |e_r| < 1 m and |e_v| < 1 mm/s."""
        t_limit = dep["tau"] * math.log(FORMATION_E0_M * max(1.0, dep["ratio"]))
        return (math.floor(t_limit / step_s) + 1) * step_s

    def test_formation_one_deputy(self):
        data = make_data_dir(os.path.join(self.tmp, "formation1"))
        # converges at ~5530 s, but a bump at 9000 s breaks the criterion again: "for good" only after it
        dep = formation_deputy("deputy", 1200.0, bump=(9000.0, 5.0, 200.0))
        t = write_formation_table(data, [dep])
        out = os.path.join(self.tmp, "formation1_out")
        proc = run_script(data, out)
        text = self.check_report(out, BASE_FIGURES | ADCS_FIGURES | FORMATION_FIGURES, set(), proc)
        lines = self.summaries(proc, text)
        self.assertEqual(len(lines), 1, lines)
        er, ev = formation_norms(dep, t)
        bad = np.nonzero((er >= 1.0) | (ev >= 1e-3))[0]
        t_conv = t[bad[-1] + 1]
        self.assertGreater(t_conv, 9000.0)
        self.assertGreater(t_conv - self.first_crossing(dep), 3000.0)
        period = 2 * math.pi * math.sqrt((RE + 400e3) ** 3 / MU)
        self.check_converged(lines[0], "chief", dep, t, t_conv, period, "orbits")
        self.assertIn("time in orbits of chief", text)
        self.assertNotIn("no cs_formation_telemetry.csv", text)

    def test_formation_three_deputies(self):
        data = make_data_dir(os.path.join(self.tmp, "formation3"), with_adcs=False)
        deps = [formation_deputy("deputy", 1200.0),
                formation_deputy("deputy-2", 1500.0, ratio=2.0, t_sat_s=400.0),   # |e_v| sets the time
                formation_deputy("deputy-3", 8000.0)]                              # still 25 m off at the end
        t = write_formation_table(data, deps)
        out = os.path.join(self.tmp, "formation3_out")
        proc = run_script(data, out)
        text = self.check_report(out, BASE_FIGURES | FORMATION_FIGURES, ADCS_FIGURES, proc)
        lines = self.summaries(proc, text)
        self.assertEqual(len(lines), 3, lines)
        period = 2 * math.pi * math.sqrt((RE + 400e3) ** 3 / MU)
        for line, dep in zip(lines[:2], deps[:2]):
            self.check_converged(line, "chief", dep, t, self.first_crossing(dep), period, "orbits")
        er, ev = formation_norms(deps[2], t)
        self.assertEqual(lines[2], "chief → deputy-3: not converged (|e_r| < 1 m and |e_v| < 1 mm/s not held at "
                                   "the end, t = %.6g s); final |e_r| = %.3g m, |e_v| = %.3g mm/s; saturated in 26 "
                                   "of %d steps (%.1f %%)." % (t[-1], er[-1], ev[-1] * 1e3, len(t),
                                                               2600.0 / len(t)))

    def test_formation_without_chief_state_in_hours(self):
        # the chief has no recorded states: no orbital period, so the formation figures use hours; this run also
        # carries an attitude command of the older layout (u instead of the plate angles)
        data = make_data_dir(os.path.join(self.tmp, "formation_h"), orbits=0.5, legacy_command=True)
        dep = formation_deputy("deputy", 300.0)
        t = write_formation_table(data, [dep], chief="lead", orbits=0.5)
        out = os.path.join(self.tmp, "formation_h_out")
        proc = run_script(data, out)
        text = self.check_report(out, BASE_FIGURES | ADCS_FIGURES | FORMATION_FIGURES, set(), proc)
        lines = self.summaries(proc, text)
        self.assertEqual(len(lines), 1, lines)
        self.check_converged(lines[0], "lead", dep, t, self.first_crossing(dep), 3600.0, "h")
        self.assertIn("time in hours", text)
        self.assertIn("LVLH, µm/s²", text)   # attitude_command.png from u

    def test_no_satellite_state_fails_clearly(self):
        data = make_data_dir(os.path.join(self.tmp, "nostate"), orbits=0.2, with_adcs=False)
        os.remove(os.path.join(data, "cs_satellite_state.csv"))
        proc = run_script(data, os.path.join(self.tmp, "nostate_out"))
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("satellite-state", proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)

    def test_missing_data_dir(self):
        proc = run_script(os.path.join(self.tmp, "does-not-exist"), os.path.join(self.tmp, "x"))
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("not a directory", proc.stderr)


if __name__ == "__main__":
    unittest.main()
