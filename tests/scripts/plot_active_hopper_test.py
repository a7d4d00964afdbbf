#!/usr/bin/env python3
"""Tests of scripts/plot_active_hopper.py.

Builds synthetic result directories (a hop and a stand, both schemes) and a
synthetic sweep.json in a temporary directory, runs both subcommands as
subprocesses and checks the figures they write, and checks the errors for
missing or malformed inputs.

Run with
  /usr/bin/python3 -m unittest tests/scripts/plot_active_hopper_test.py
or
  /usr/bin/python3 tests/scripts/plot_active_hopper_test.py
"""

import json
import math
import os
import shutil
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
import plot_test_support  # noqa: E402
from plot_test_support import png_size  # noqa: E402
SCRIPT = os.path.normpath(
    os.path.join(HERE, "..", "..", "scripts", "plot_active_hopper.py"))

FIG5 = "fig5_work_vs_apex_height"
KNOTS = 40
PARAMETERS = {"m_mb": 0.95, "m3": 0.05, "k_l": 10.0, "zeta_l": 0.2,
              "r_foot": 0.05, "m_r": 2.4, "l0": 1.0, "g": 1.0}


def hop_trajectory(h, stand):
    """A closed-form periodic pattern with a flight phase, a stance with a
    half-sine force and a motor that pushes in the second half of stance (or
    a constant stance for the standing variant)."""
    t = [k * h for k in range(KNOTS)]
    duration = t[-1]
    q, qd, tau, lam, energy = [], [], [], [], []
    for k, tk in enumerate(t):
        s = tk / duration
        if stand:
            y, l, u, force, torque = 1.3, 1.25, 0.345, 0.98, 0.98
        else:
            y = 1.3 - 0.55 * math.sin(math.pi * s) ** 2
            in_stance = 0.3 < s < 0.7
            phase = (s - 0.3) / 0.4
            l = min(1.0, y - 0.05) if in_stance else 1.0
            u = 0.1 * math.sin(math.pi * phase) if in_stance and phase > 0.5 \
                else 0.0
            force = 3.0 * math.sin(math.pi * phase) if in_stance else 0.0
            torque = force + 0.5
        q.append([y, l, u])
        qd.append([0.0, 0.0, 0.0])
        tau.append([None] if k == 0 else [torque])
        lam.append([force])
        energy.append(1.3)
    energy[-1] = None  # a non-finite value, written as null
    return {"t": t, "q": q, "qd": qd, "tau": tau, "lambda": lam,
            "energy": energy}


def write_result(directory, problem, scheme, usable=True, work=0.25,
                 h=0.065):
    os.makedirs(directory, exist_ok=True)
    result = {
        "problem": {"name": problem, "cost": "positive_work"},
        "scheme": scheme, "knots": KNOTS, "h": h, "usable": usable,
        "message": "synthetic",
        "metrics": {"positive_work": work, "solve_time_s": 0.1},
        "model": {"name": "hopper1d", "coordinates": ["y", "l", "u_l"],
                  "inputs": ["tau_l"], "contact_forces": ["lambda_y"],
                  "parameters": PARAMETERS},
        "trajectory": hop_trajectory(h, problem == "hopper_stand"),
    }
    with open(os.path.join(directory, "result.json"), "w",
              encoding="utf-8") as f:
        json.dump(result, f)


def write_sweep(directory):
    os.makedirs(directory, exist_ok=True)
    points = []
    for scheme, factor in (("backward_euler", 2.0),
                           ("partial_trapezoid", 1.0)):
        previous = None
        for i, apex in enumerate((1.1, 1.15, 1.2, 1.25, 1.3, 1.35, 1.4)):
            name = f"{scheme}_apex_height{apex:g}"
            usable = not (scheme == "backward_euler" and i == 5)
            work = factor * 0.9 * (apex - 1.05)
            if scheme == "partial_trapezoid" and i == 6:
                work, usable = None, False  # a failed solve
            points.append({
                "apex_height": apex, "scheme": scheme, "knots": KNOTS,
                "usable": usable, "positive_work": work, "h": 0.06,
                "stride_time": 2.5, "solve_time_s": 0.4, "directory": name,
                "warm_start": previous, "message": "synthetic"})
            previous = name
    # The multiple-shooting reference, one height not usable.
    reference = [{"apex_height": apex, "usable": apex != 1.4,
                  "positive_work": 0.8 * (apex - 1.05) if apex != 1.4
                  else None, "time_s": 30.0, "message": "synthetic",
                  "directory": f"shooting_apex_height{apex:g}",
                  "refined": f"partial_trapezoid_apex_height{apex:g}"}
                 for apex in (1.1, 1.2, 1.3, 1.4)]
    with open(os.path.join(directory, "sweep.json"), "w",
              encoding="utf-8") as f:
        json.dump({"problem": "hopper_hop", "parameter": "apex_height",
                   "points": points, "reference": reference}, f)








def run_script(*args):
    return plot_test_support.run_script(SCRIPT, *args)


def load_module():
    return plot_test_support.load_module("plot_active_hopper", SCRIPT)


class PlotActiveHopperTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_active_hopper_")
        cls.result_dirs = []
        for problem in ("hopper_hop", "hopper_stand"):
            for scheme in ("backward_euler", "partial_trapezoid"):
                d = os.path.join(cls.tmp, f"{problem}_{scheme}")
                write_result(d, problem, scheme,
                             usable=not (problem == "hopper_stand"
                                         and scheme == "backward_euler"))
                cls.result_dirs.append(d)
        cls.out_base = os.path.join(cls.tmp, "figures", "fig4_active")
        cls.traj = run_script("trajectories", cls.out_base, *cls.result_dirs)
        cls.sweep_dir = os.path.join(cls.tmp, "sweep")
        write_sweep(cls.sweep_dir)
        cls.sweep = run_script("sweep", cls.sweep_dir)

    @classmethod
    def tearDownClass(cls):
        if os.environ.get("KEEP_PLOTS"):  # for looking at the figures
            print(f"\nplots kept in {cls.tmp}", file=sys.stderr)
        else:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def _check_figures(self, result, base):
        self.assertEqual(result.returncode, 0, result.stderr)
        expected = [f"{base}.png", f"{base}.svg"]
        self.assertEqual(sorted(result.stdout.split()), sorted(expected))
        for path in expected:
            self.assertTrue(os.path.isfile(path), path)
            self.assertGreater(os.path.getsize(path), 10000, path)
            self.assertFalse(os.path.exists(path + ".tmp"), path)
        width, height = png_size(expected[0])
        self.assertGreaterEqual(width, 800)
        self.assertGreaterEqual(height, 500)
        self.assertLessEqual(width, 10000)
        self.assertLessEqual(height, 10000)
        root = ET.parse(expected[1]).getroot()
        self.assertTrue(root.tag.endswith("svg"), root.tag)
        with open(expected[1], encoding="utf-8") as f:
            return f.read()

    def test_trajectories(self):
        svg = self._check_figures(self.traj, self.out_base)
        # Matplotlib writes text as glyph paths but keeps it in comments.
        for text in ("hopper_hop", "hopper_stand", "Backward Euler",
                     "Partial trapezoidal", "W = 0.25", "not usable"):
            self.assertIn(text, svg)

    def test_trajectories_extension_dropped(self):
        base = os.path.join(self.tmp, "single")
        result = run_script("trajectories", base + ".png",
                            self.result_dirs[0])
        self._check_figures(result, base)

    def test_sweep(self):
        svg = self._check_figures(self.sweep,
                                  os.path.join(self.sweep_dir, FIG5))
        for text in ("apex height y(t0) [l0]", "positive work W [m0 g l0]",
                     "Backward Euler", "Partial trapezoidal", "not usable",
                     "multiple shooting (reference)"):
            self.assertIn(text, svg)

    def test_help(self):
        for args in (("--help",), ("trajectories", "--help"),
                     ("sweep", "--help")):
            with self.subTest(args=args):
                result = run_script(*args)
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertIn("usage", result.stdout)

    def test_interval_power_and_work(self):
        module = load_module()
        import numpy as np
        t = np.array([0.0, 0.5, 1.0, 2.0])
        u = np.array([0.0, 1.0, 0.5, 1.5])
        tau = np.array([math.nan, 2.0, 4.0, -1.0])
        np.testing.assert_allclose(module.interval_power(t, u, tau),
                                   [4.0, -4.0, -1.0])
        self.assertAlmostEqual(module.positive_work(u, tau), 2.0)
        lam = np.array([5.0, 0.0, 1.0, 2.0])
        self.assertEqual(module.contact_intervals(t, lam), [[0.5, 2.0]])

    # -- errors ------------------------------------------------------------

    def _assert_one_line_error(self, result):
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        lines = result.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, result.stderr)
        self.assertIn("error", lines[0])
        self.assertEqual(result.stdout, "")

    def test_no_arguments(self):
        self._assert_one_line_error(run_script())
        self._assert_one_line_error(run_script("trajectories", "out"))
        self._assert_one_line_error(run_script("bogus"))

    def test_missing_result_directory(self):
        missing = os.path.join(self.tmp, "does_not_exist")
        with tempfile.TemporaryDirectory() as d:
            result = run_script("trajectories", os.path.join(d, "fig"),
                                self.result_dirs[0], missing)
            self._assert_one_line_error(result)
            self.assertIn("does_not_exist", result.stderr)
            self.assertEqual(os.listdir(d), [])

    def test_missing_result_json(self):
        with tempfile.TemporaryDirectory() as d:
            self._assert_one_line_error(
                run_script("trajectories", os.path.join(d, "fig"), d))

    def test_malformed_result_json(self):
        with open(os.path.join(self.result_dirs[0], "result.json"),
                  encoding="utf-8") as f:
            good = json.load(f)

        def variant(change):
            root = json.loads(json.dumps(good))
            change(root)
            return json.dumps(root)

        cases = {
            "truncated": '{"trajectory": {',
            "not an object": "[1, 2]",
            "no trajectory": variant(lambda r: r.pop("trajectory")),
            "no scheme": variant(lambda r: r.pop("scheme")),
            "no tau": variant(lambda r: r["trajectory"].pop("tau")),
            "short q": variant(lambda r: r["trajectory"]["q"].pop()),
            "bad row": variant(
                lambda r: r["trajectory"]["q"].__setitem__(3, [1.0])),
            "string value": variant(
                lambda r: r["trajectory"]["lambda"].__setitem__(2, ["x"])),
            "decreasing t": variant(
                lambda r: r["trajectory"]["t"].__setitem__(5, -1.0)),
            "one knot": variant(lambda r: r["trajectory"].update(
                {k: v[:1] for k, v in r["trajectory"].items()})),
        }
        for name, text in cases.items():
            with self.subTest(case=name), tempfile.TemporaryDirectory() as d:
                with open(os.path.join(d, "result.json"), "w",
                          encoding="utf-8") as f:
                    f.write(text)
                self._assert_one_line_error(
                    run_script("trajectories", os.path.join(d, "fig"), d))

    def test_missing_sweep(self):
        missing = os.path.join(self.tmp, "no_sweep_here")
        result = run_script("sweep", missing)
        self._assert_one_line_error(result)
        self.assertIn("no_sweep_here", result.stderr)
        with tempfile.TemporaryDirectory() as d:
            self._assert_one_line_error(run_script("sweep", d))

    def test_malformed_sweep_json(self):
        point = {"apex_height": 1.2, "scheme": "backward_euler",
                 "knots": 40, "usable": True, "positive_work": 0.3}
        cases = {
            "truncated": '{"points": [',
            "not an object": "[1]",
            "no points": "{}",
            "empty points": '{"points": []}',
            "point not an object": '{"points": [3]}',
            "no scheme": json.dumps({"points": [
                {k: v for k, v in point.items() if k != "scheme"}]}),
            "no apex height": json.dumps({"points": [
                {k: v for k, v in point.items() if k != "apex_height"}]}),
            "string work": json.dumps({"points": [
                dict(point, positive_work="0.3")]}),
            "usable not bool": json.dumps({"points": [
                dict(point, usable="yes")]}),
            "reference not a list": json.dumps({"points": [point],
                                                "reference": {}}),
            "reference without height": json.dumps({
                "points": [point],
                "reference": [{"usable": True, "positive_work": 0.1}]}),
            "reference string work": json.dumps({
                "points": [point], "reference": [
                    {"apex_height": 1.2, "usable": True,
                     "positive_work": "0.1"}]}),
        }
        for name, text in cases.items():
            with self.subTest(case=name), tempfile.TemporaryDirectory() as d:
                with open(os.path.join(d, "sweep.json"), "w",
                          encoding="utf-8") as f:
                    f.write(text)
                self._assert_one_line_error(run_script("sweep", d))
                self.assertEqual(os.listdir(d), ["sweep.json"])


if __name__ == "__main__":
    unittest.main()
