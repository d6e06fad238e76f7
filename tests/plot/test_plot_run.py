"""Tests of tools/plot/plot_run.py: the pure helpers against closed forms, and the script end to end on a synthetic
data dir (a Kepler + J2-secular chief/deputy formation a few hundred metres apart, exponential density, dipole
field, cylindrical eclipse, ADCS telemetry with a mode change) laid out as `constellation plot` exports it."""

import csv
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


def make_data_dir(path, step_s=10.0, orbits=2.0, with_adcs=True, with_relative=True):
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
        rows = [[log0 + k * 1000 + 4, "deputy", "chief", k, t[k], 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0,
                 2e-6 * math.sin(t[k] / 900), 0.0, -1e-6 * math.cos(t[k] / 900)] for k in range(steps)]
        write_csv(os.path.join(path, "cs_attitude_command.csv"),
                  ["log_time_ns", "target_sat_id", "source_sat_id", "step", "t_s (s)"] +
                  vec_header("plate_normal_lvlh", 3) + vec_header("q_body_to_lvlh", 4) +
                  vec_header("u_commanded_m_s2", 3, "m/s^2"), rows)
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


def run_script(data_dir, out_dir):
    return subprocess.run([PYTHON, SCRIPT, data_dir, "--out", out_dir], capture_output=True, text=True,
                          timeout=300, env=dict(os.environ, MPLBACKEND="Agg"))


BASE_FIGURES = {"ground_track.png", "altitude.png", "orbital_elements.png", "density.png", "magnetic_field.png",
                "eclipse.png", "relative_lvlh.png"}
ADCS_FIGURES = {"attitude_errors.png", "wheel_momenta.png", "wheel_torques.png", "friction_estimates.png",
                "dipole.png", "attitude_command.png"}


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
        text = self.check_report(out, BASE_FIGURES | ADCS_FIGURES, set(), proc)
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
        text = self.check_report(out, BASE_FIGURES, ADCS_FIGURES, proc)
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
