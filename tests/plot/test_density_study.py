"""Tests of tools/sweep/density_mismatch_study.py ([AERO] §3.3 density-mismatch study): the LQR functional J
against a hand-computed value on a synthetic cs/formation_telemetry CSV, the verdict (growth) logic, the
threshold estimate, the scenario substitution, and the script end to end with --analyse-only on synthetic case
folders (no simulation is run)."""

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
SCRIPT = os.path.join(SOURCE_DIR, "tools", "sweep", "density_mismatch_study.py")
SCENARIO = os.path.join(SOURCE_DIR, "scenarios", "formation-full-340km.yaml")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

spec = importlib.util.spec_from_file_location("density_mismatch_study", SCRIPT)
dms = importlib.util.module_from_spec(spec)
spec.loader.exec_module(dms)

PERIOD = 5471.3   # s, about the 340 km orbit of the scenario


def header():
    """The columns of `constellation export` for FormationTelemetry (IDL order, units of field_units.cpp)."""
    h = ["log_time_ns", "chief_id", "deputy_id", "step", "t_s (s)"]
    for base, unit in (("r_measured_lvlh_m", " (m)"), ("v_measured_lvlh_m_s", " (m/s)"),
                       ("r_desired_lvlh_m", " (m)"), ("v_desired_lvlh_m_s", " (m/s)")):
        h += [f"{base}[{i}]{unit}" for i in range(3)]
    h += [f"deviation[{i}]" for i in range(6)]
    h += [f"u_commanded_m_s2[{i}] (m/s^2)" for i in range(3)]
    h += [f"u_allocated_m_s2[{i}] (m/s^2)" for i in range(3)]
    h += [f"delta_f_true_m_s2[{i}] (m/s^2)" for i in range(3)]
    h += ["theta_deputy_rad (rad)", "phi_deputy_rad (rad)", "theta_chief_rad (rad)", "phi_chief_rad (rad)",
          "saturated"]
    return h


def write_telemetry(path, rows):
    """rows: (deputy, step, t, e[6], u[3], u_alloc[3] or None, saturated)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header())
        for dep, step, t, e, u, ua, sat in rows:
            ua = u if ua is None else ua
            w.writerow([int(t * 1e9), "chief", dep, step, repr(float(t))] + ["0"] * 12
                       + [repr(float(x)) for x in e] + [repr(float(x)) for x in u]
                       + [repr(float(x)) for x in ua] + ["0"] * 3 + ["0"] * 4 + ["true" if sat else "false"])


def synthetic_rows(rate_per_s, t_end, dt=10.0, amplitude=200.0, deputy="deputy", sat=False):
    """A deviation rotating at the orbital rate with an envelope A exp(rate t), and u = -k e-like commands."""
    w = 2 * math.pi / PERIOD
    rows = []
    for k, t in enumerate(np.arange(0.0, t_end + 1e-9, dt)):
        a = amplitude * math.exp(rate_per_s * t)
        e = [a * math.cos(w * t), 0.05 * a * math.sin(w * t), 0.5 * a * math.sin(w * t),
             -a * w * math.sin(w * t), 0.05 * a * w * math.cos(w * t), 0.5 * a * w * math.cos(w * t)]
        u = [-1e-9 * e[0], -1e-10 * e[1], -1e-10 * e[2]]
        rows.append((deputy, k * 10, t, e, u, None, sat and k % 2 == 0))
    return rows


class FunctionalTest(unittest.TestCase):
    R_X, R_YZ = 4e13, 1e14

    def rows(self):
        # f = e'e + u'Ru at each sample (hand-computed):
        #   t = 0:  e'e = 3² + 4² = 25,  u'Ru = 4e13 (1e-6)² = 40                       -> f0 = 65
        #   t = 10: e'e = 0.1² + 0.2² + 0.2² = 0.09, u'Ru = 1e14 ((1e-6)² + (2e-6)²) = 500 -> f1 = 500.09
        #   t = 20: e'e = 1 + 4 + 4 = 9, u = 0                                          -> f2 = 9
        # J = 10 (65 + 500.09)/2 + 10 (500.09 + 9)/2 = 2825.45 + 2545.45 = 5370.9
        return [("deputy", 0, 0.0, [3, 0, 4, 0, 0, 0], [1e-6, 0, 0], [5e-7, 0, 0], True),
                ("deputy", 1, 10.0, [0, 0, 0, 0.1, 0.2, 0.2], [0, 1e-6, 2e-6], [0, 1e-6, 2e-6], False),
                ("deputy", 2, 20.0, [1, 2, 2, 0, 0, 0], [0, 0, 0], [0, 0, 0], False)]

    def test_trapezoid_against_hand_value(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "cs_formation_telemetry.csv")
            write_telemetry(path, self.rows())
            tel = dms.read_telemetry(path)
        self.assertEqual(list(tel), ["deputy"])
        dep = tel["deputy"]
        j, je, ju = dms.lqr_functional(dep["t"], dep["e"], dep["u"], self.R_X, self.R_YZ)
        self.assertAlmostEqual(j, 5370.9, places=9)
        self.assertAlmostEqual(je, 10 * (25 + 0.09) / 2 + 10 * (0.09 + 9) / 2, places=9)
        self.assertAlmostEqual(ju, 10 * (40 + 500) / 2 + 10 * 500 / 2, places=9)
        # With u_allocated: the first sample's u'Ru is 4e13 (5e-7)² = 10 instead of 40 -> J - 150.
        ja, _, _ = dms.lqr_functional(dep["t"], dep["e"], dep["u_alloc"], self.R_X, self.R_YZ)
        self.assertAlmostEqual(ja, 5370.9 - 150, places=9)
        self.assertEqual(dep["saturated"].tolist(), [1.0, 0.0, 0.0])

    def test_window_duplicates_and_deputies(self):
        rows = self.rows()
        # A repeated step (the last row wins), a sample after T (excluded), and a second deputy (summed).
        rows.insert(1, ("deputy", 1, 10.0, [100, 0, 0, 0, 0, 0], [0, 0, 0], None, False))
        rows.append(("deputy", 3, 30.0, [1e6, 0, 0, 0, 0, 0], [0, 0, 0], None, False))
        rows += [("d2", 0, 0.0, [1, 0, 0, 0, 0, 0], [0, 0, 0], None, False),
                 ("d2", 1, 10.0, [1, 0, 0, 0, 0, 0], [0, 0, 0], None, False),
                 ("d2", 2, 20.0, [1, 0, 0, 0, 0, 0], [0, 0, 0], None, False)]
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "cs_formation_telemetry.csv")
            write_telemetry(path, rows)
            tel = dms.read_telemetry(path)
        self.assertEqual(sorted(tel), ["d2", "deputy"])
        res = dms.analyse_case(tel, {"r_x": self.R_X, "r_yz": self.R_YZ, "controller_period_s": 10},
                               t_end=20.0, period_s=PERIOD)
        self.assertAlmostEqual(res["deputies"]["deputy"]["J"], 5370.9, places=9)
        self.assertAlmostEqual(res["deputies"]["d2"]["J"], 20.0, places=12)
        self.assertAlmostEqual(res["J"], 5390.9, places=9)
        self.assertEqual(res["samples"], 6)     # 3 + 3 rows in [0, T]: the duplicate step and t = 30 s dropped
        self.assertLess(res["max_e_r_m"], 1e3)  # the sample after T is not in the metrics either

    def test_missing_columns(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "x.csv")
            with open(path, "w") as f:
                f.write("log_time_ns,step,t_s (s)\n1,0,0\n")
            with self.assertRaises(ValueError):
                dms.read_telemetry(path)


class VerdictTest(unittest.TestCase):
    def metrics(self, rate, t_end):
        rows = synthetic_rows(rate, t_end)
        t = np.array([r[2] for r in rows])
        e = np.array([r[3] for r in rows])
        return dms.growth_metrics(t, e, PERIOD)

    def test_converging_and_diverging(self):
        conv = self.metrics(-1e-4, 3 * PERIOD)
        self.assertEqual(conv["growth_basis"], "peak |e_r| last orbit / first orbit")
        # Peak of |e_r| over an orbit of a decaying envelope: at the orbit's start (|e_r| = a at t = 0 and ~a at
        # the start of the last orbit, since |(cos, .05 sin, .5 sin)| <= 1 with equality at cos = ±1).
        self.assertAlmostEqual(conv["peak_e_r_first_orbit_m"], 200.0, places=6)
        self.assertLess(conv["growth"], math.exp(-1e-4 * 2 * PERIOD) * 1.01)
        self.assertEqual(dms.verdict(conv["growth"], conv["finite"]), "converges")
        div = self.metrics(+5e-5, 3 * PERIOD)
        self.assertGreater(div["growth"], 1)
        self.assertEqual(dms.verdict(div["growth"], div["finite"]), "diverges")

    @staticmethod
    def hcw(c, t, w):
        """[AERO] eq. 2 and its derivative: the free HCW motion of constants c = (c1..c6), rows (x, y, z, vx, vy,
        vz) at times t."""
        c1, c2, c3, c4, c5, c6 = c
        s, co = np.sin(w * t), np.cos(w * t)
        return np.column_stack([-3 * c1 * w * t + 2 * c2 * co - 2 * c3 * s + c4, c5 * s + c6 * co,
                                2 * c1 + c2 * s + c3 * co, -3 * c1 * w - 2 * c2 * w * s - 2 * c3 * w * co,
                                c5 * w * co - c6 * w * s, c2 * w * co - c3 * w * s])

    def test_hcw_extent(self):
        w = 2 * math.pi / PERIOD
        t = np.linspace(0, 1.5 * PERIOD, 200)
        # The paper's manoeuvre: e(0) is the free motion of Δc = c - c~ = (0, 0, 100, 0, 10, 0) m: along-track
        # semi-axis 2 c3 = 200 m and cross-track amplitude 10 m -> sqrt(200² + 10²) = 200.2498 m at any phase.
        h = dms.hcw_extent(self.hcw((0, 0, 100, 0, 10, 0), t, w), w)
        np.testing.assert_allclose(h, math.hypot(200, 10), rtol=1e-9)
        # Any constants without drift: constant; c1 and c4 enter as drift per orbit 6 pi c1 and offset c4.
        h = dms.hcw_extent(self.hcw((0, 30, -40, 7, 3, -2), t, w), w)
        np.testing.assert_allclose(h, math.sqrt(4 * 2500 + 9 + 4 + 49), rtol=1e-9)
        self.assertAlmostEqual(float(dms.hcw_extent(self.hcw((1, 0, 0, 0, 0, 0), np.zeros(1), w), w)[0]),
                               6 * math.pi, places=9)

    def test_short_run_uses_the_hcw_extent(self):
        # A free HCW motion shrunk by exp(rate t): its extent is exp(rate t) times the free one (homogeneous), so
        # growth = exp(rate T) whatever the phase at T, while |e_r|(T)/|e_r|(0) depends on the phase.
        w = 2 * math.pi / PERIOD
        rate, T = -1e-4, 0.8 * PERIOD
        t = np.arange(0, T + 1e-9, 10.0)
        e = self.hcw((0, 0, 100, 0, 10, 0), t, w) * np.exp(rate * t)[:, None]
        m = dms.growth_metrics(t, e, PERIOD)
        self.assertEqual(m["growth_basis"], "HCW extent final / initial (run shorter than 2 orbits)")
        self.assertAlmostEqual(m["growth"], math.exp(rate * t[-1]), places=9)
        self.assertAlmostEqual(m["initial_hcw_extent_m"], math.hypot(200, 10), places=6)
        self.assertEqual(dms.verdict(m["growth"]), "converges")
        m = dms.growth_metrics(t, e, None)       # no period: |e_r| final / initial
        self.assertAlmostEqual(m["growth"], m["final_e_r_m"] / m["initial_e_r_m"], places=12)

    def test_edges(self):
        self.assertEqual(dms.verdict(1.0), "diverges")          # not smaller: no convergence
        self.assertEqual(dms.verdict(0.999), "converges")
        self.assertEqual(dms.verdict(float("nan")), "diverges")
        self.assertEqual(dms.verdict(0.5, finite=False), "diverges")


class ThresholdTest(unittest.TestCase):
    def test_interpolated(self):
        pts = [(5e-12, "diverges", 3.0), (7e-12, "diverges", 1.5), (1e-11, "converges", 0.5),
               (2e-11, "converges", 0.8)]
        th = dms.estimate_threshold(pts)
        self.assertTrue(th["found"])
        self.assertEqual(th["bracket"], [7e-12, 1e-11])
        self.assertTrue(th["monotone"])
        # ln ρ* = ln 7e-12 + ln 1.5 / (ln 1.5 − ln 0.5) · ln(1e-11 / 7e-12)
        #       = ln 7e-12 + 0.405465 / 1.098612 · 0.356675 = ln 7e-12 + 0.131638 -> ρ* = 7.98488e-12
        self.assertAlmostEqual(th["rho"] / 1e-12, 7.98488, places=4)
        self.assertRegex(th["message"], r"^threshold rho=7\.985e-12 \(diverges below, converges above\)$")

    def test_geometric_mean_when_growth_not_usable(self):
        th = dms.estimate_threshold([(8e-12, "diverges", float("inf")), (1.25e-11, "converges", 0.3)])
        self.assertAlmostEqual(th["rho"], math.sqrt(8e-12 * 1.25e-11), delta=1e-20)
        self.assertEqual(th["method"], "geometric mean of the bracket")

    def test_no_threshold(self):
        th = dms.estimate_threshold([(1e-11, "converges", 0.2), (2e-11, "converges", 0.4)])
        self.assertFalse(th["found"])
        self.assertIn("every case converges", th["message"])
        th = dms.estimate_threshold([(1e-11, "diverges", 2.0), (2e-11, "diverges", 1.1)])
        self.assertIn("every case diverges", th["message"])
        th = dms.estimate_threshold([(1e-11, "converges", 0.5), (2e-11, "diverges", 1.1)])
        self.assertFalse(th["found"])
        th = dms.estimate_threshold([])
        self.assertFalse(th["found"])

    def test_non_monotone(self):
        th = dms.estimate_threshold([(5e-12, "converges", 0.9), (7e-12, "diverges", 1.2),
                                     (1e-11, "converges", 0.6), (2e-11, "failed", None)])
        self.assertTrue(th["found"])
        self.assertEqual(th["bracket"], [7e-12, 1e-11])
        self.assertFalse(th["monotone"])
        self.assertIn("5e-12", th["note"])


class ScenarioTextTest(unittest.TestCase):
    def test_only_the_key_changes(self):
        with open(SCENARIO) as f:
            text = f.read()
        out = dms.case_scenario(text, 7e-12, 11000, "src")
        a, b = text.split("\n"), out.split("\n")
        self.assertTrue(b[0].startswith("# Generated by"))
        b = b[1:]
        self.assertEqual(len(a), len(b))
        changed = [(x, y) for x, y in zip(a, b) if x != y]
        self.assertEqual(len(changed), 2)
        self.assertRegex(changed[0][1], r"^duration_s: 11000$")
        self.assertRegex(changed[1][1], r"^    assumed_density_kg_m3: 7e-12 +# the controller's constant")
        p = dms.scenario_params(out)
        self.assertEqual((p["r_x"], p["r_yz"], p["assumed_density_kg_m3"]), (4.5e13, 4e14, 7e-12))
        self.assertAlmostEqual(p["orbit_period_s"], 2 * math.pi * math.sqrt(6711e3 ** 3 / 3.986004418e14), 6)

    def test_missing_key(self):
        base = "name: x\nduration_s: 10\nformation:\n  chief: a\n  controller:\n    period_s: 10\n" \
               "    r_x: 1\n# assumed_density_kg_m3: 1e-11\nsatellites: []\n"
        with self.assertRaisesRegex(dms.ScenarioTextError, "no 'formation: controller: assumed_density"):
            dms.set_assumed_density(base, 1e-11)
        with self.assertRaisesRegex(dms.ScenarioTextError, "k_m_s2"):
            dms.set_assumed_density(base.replace("    r_x: 1\n", "    r_x: 1\n    k_m_s2: 1e-5\n"), 1e-11)
        with self.assertRaisesRegex(dms.ScenarioTextError, "no top-level 'formation:'"):
            dms.set_assumed_density("name: x\nsatellites: []\n", 1e-11)
        # A same-named key elsewhere (another block, deeper level) is not touched.
        other = base.replace("# assumed_density_kg_m3: 1e-11\n", "    assumed_density_kg_m3: 1e-11\n") + \
            "study:\n  controller:\n    assumed_density_kg_m3: 5\n"
        out = dms.set_assumed_density(other, 2e-11)
        self.assertIn("    assumed_density_kg_m3: 2e-11\n", out)
        self.assertIn("    assumed_density_kg_m3: 5\n", out)
        self.assertIn("duration_s: 5\n", dms.set_duration("name: x\nduration_s: 10  # c\n", 5).replace("  # c", ""))


class AnalyseOnlyTest(unittest.TestCase):
    def test_end_to_end(self):
        with open(SCENARIO) as f:
            text = f.read()
        T = 3 * PERIOD
        rates = {6e-12: +4e-5, 1e-11: -1.5e-4, 2e-11: -6e-5}   # diverging below, converging ever slower above
        tmp = tempfile.mkdtemp(prefix="density_study_test_")
        try:
            for rho, rate in rates.items():
                d = os.path.join(tmp, "cases", dms.density_name(rho))
                os.makedirs(d)
                with open(os.path.join(d, "scenario.yaml"), "w") as f:
                    f.write(dms.case_scenario(text, rho, T, SCENARIO))
                write_telemetry(os.path.join(d, "csv", "cs_formation_telemetry.csv"),
                                synthetic_rows(rate, T, sat=rho < 1e-11))
            # A failed case: its folder and case.json, no telemetry.
            d = os.path.join(tmp, "cases", "8e-12")
            os.makedirs(d)
            with open(os.path.join(d, "case.json"), "w") as f:
                json.dump({"case": "8e-12", "ok": False, "error": "constellation run failed (exit status 1)"}, f)
            p = subprocess.run([PYTHON, SCRIPT, SCENARIO, "--out", tmp, "--analyse-only", "--duration", repr(T)],
                               capture_output=True, text=True, timeout=300,
                               env=dict(os.environ, MPLBACKEND="Agg"))
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)      # one case failed
            last = p.stdout.strip().splitlines()[-1]
            m = re.match(r"^threshold rho=(\S+) \(diverges below, converges above\)$", last)
            self.assertIsNotNone(m, p.stdout + p.stderr)
            rho_star = float(m.group(1))
            self.assertTrue(6e-12 < rho_star < 1e-11, rho_star)
            for name in ("table.csv", "table.md", "summary.json", "density_mismatch.png", "deviation_norms.png"):
                self.assertTrue(os.path.getsize(os.path.join(tmp, name)) > 0, name)
            with open(os.path.join(tmp, "table.csv")) as f:
                rows = {r["case"]: r for r in csv.DictReader(f)}
            self.assertEqual(sorted(rows, key=float), ["6e-12", "8e-12", "1e-11", "2e-11"])
            self.assertEqual(rows["8e-12"]["status"], "failed")
            self.assertIn("exit status 1", rows["8e-12"]["error"])
            self.assertEqual([rows[c]["verdict"] for c in ("6e-12", "1e-11", "2e-11")],
                             ["diverges", "converges", "converges"])
            # J0 = J at the reference 1e-11 (no --linear): J/J0 = 1 there, and the slower 2e-11 has J/J0 > 1.
            self.assertAlmostEqual(float(rows["1e-11"]["J_over_J0"]), 1.0, places=12)
            self.assertGreater(float(rows["2e-11"]["J_over_J0"]), 1.0)
            self.assertGreater(float(rows["6e-12"]["J_over_J0"]), float(rows["2e-11"]["J_over_J0"]))
            # The threshold is the growth = 1 crossing of the log-log interpolation between 6e-12 and 1e-11.
            g6, g10 = float(rows["6e-12"]["growth"]), float(rows["1e-11"]["growth"])
            x = math.log(6e-12) - math.log(g6) * (math.log(1e-11) - math.log(6e-12)) / (math.log(g10) - math.log(g6))
            self.assertAlmostEqual(rho_star / math.exp(x), 1.0, places=3)
            with open(os.path.join(tmp, "summary.json")) as f:
                s = json.load(f)
            self.assertEqual(s["J0"]["source"], "reference")
            self.assertTrue(s["threshold"]["found"])
            self.assertEqual(s["threshold"]["bracket"], [6e-12, 1e-11])
            # J of a case from the CSV, recomputed here by the trapezoid rule.
            rows_1e11 = synthetic_rows(rates[1e-11], T)
            t = np.array([r[2] for r in rows_1e11])
            f_ = np.array([sum(x * x for x in r[3]) + 4.5e13 * r[4][0] ** 2 + 4e14 * (r[4][1] ** 2 + r[4][2] ** 2)
                           for r in rows_1e11])
            self.assertAlmostEqual(float(rows["1e-11"]["J"]) / float(np.sum((f_[1:] + f_[:-1]) / 2 * np.diff(t))),
                                   1.0, places=9)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
