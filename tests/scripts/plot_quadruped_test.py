#!/usr/bin/env python3
"""Tests of scripts/plot_quadruped.py.

Builds synthetic quadruped results (a trot's half stride and a full
stride) in a temporary directory, runs the script as a subprocess and
checks the figures and the animation it writes, checks the mirrored
completion of a half stride and the footfall bars on the script's reader,
checks the errors for a result that is not a quadruped's, and (with
$CERES_GAIT_BINARY, as ctest sets it) that `ceres_gait plot` runs this
script on a quadruped result.

Run with
  /usr/bin/python3 -m unittest tests/scripts/plot_quadruped_test.py
"""

import json
import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
import plot_test_support  # noqa: E402
from PIL import Image  # noqa: E402
from plot_biped_test import write_result as write_biped_result  # noqa: E402

SCRIPT = os.path.normpath(
    os.path.join(HERE, "..", "..", "scripts", "plot_quadruped.py"))
LEGS = ("HL", "HR", "FL", "FR")
KNOTS = 21


def coordinates():
    names = ["x", "y", "phi"]
    for leg in LEGS:
        names += ["alpha_" + leg, "l_" + leg]
    return names + ["u_alpha" + leg for leg in LEGS] + [
        "u_l" + leg for leg in LEGS]


def forces():
    return [f"lambda_{axis}{leg}" for leg in LEGS for axis in "xy"]


def write_result(directory, speed, label, half_stride=True):
    """A trot's half stride (HL and FR loaded on intervals 1-15, HR and FL
    swinging, alpha_HL = -alpha_HR = 0.1 k / N), or the same grid as a full
    stride."""
    h = 0.05
    q, lam, t = [], [], []
    for k in range(KNOTS):
        swing = 0.1 * k / KNOTS
        row = [speed * k * h, 1.0, 0.0]
        for leg in LEGS:
            row += [swing if leg in ("HL", "FR") else -swing, 1.0]
        q.append(row + [0.0] * 8)
        stance = 1.0 if 1 <= k <= 15 else 0.0
        forces_k = []
        for leg in LEGS:
            forces_k += [0.0, stance if leg in ("HL", "FR") else 0.0]
        lam.append(forces_k)
        t.append(k * h)
    stride = "half_stride" if half_stride else "full_stride"
    root = {
        "problem": {"name": "quadruped", stride: {"speed": speed}},
        "model": {"name": "planar_quadruped", "coordinates": coordinates(),
                  "contact_forces": forces(),
                  "parameters": {"l1": 0.75, "r_foot": 0.05}},
        "scheme": "partial_trapezoid", "knots": KNOTS, "h": h,
        "usable": True, "metrics": {"cost_of_transport": 0.2},
        "gait": {"label": label},
        "trajectory": {"t": t, "q": q, "lambda": lam},
    }
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "result.json"), "w") as f:
        json.dump(root, f)


class PlotQuadrupedTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_quadruped_")
        cls.half = os.path.join(cls.tmp, "half")
        cls.full = os.path.join(cls.tmp, "full")
        write_result(cls.half, 1.5, "trot")
        write_result(cls.full, 1.0, "other", half_stride=False)
        cls.module = plot_test_support.load_module("plot_quadruped", SCRIPT)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_writes_stick_figures_and_footfalls(self):
        out = os.path.join(self.tmp, "figures")
        result = plot_test_support.run_script(SCRIPT, "gait", out, self.half,
                                              self.full)
        self.assertEqual(result.returncode, 0, result.stderr)
        for base in ("quadruped_stick_figures", "quadruped_footfalls"):
            for extension in ("png", "svg"):
                self.assertIn(os.path.join(out, f"{base}.{extension}"),
                              result.stdout.split())
        with open(os.path.join(out, "quadruped_footfalls.svg"),
                  encoding="utf-8") as f:
            svg = f.read()
        for text in LEGS + ("v = 1.50: trot", "v = 1.00: other"):
            self.assertIn(text, svg)

    def test_half_stride_is_completed_by_the_mirror(self):
        gait = self.module.read_gait(self.half)
        self.assertEqual(len(gait["t"]), 2 * KNOTS - 1)
        q = gait["q"]
        # Knot N-1 + k is knot k with HL <-> HR, FL <-> FR, x advanced.
        distance = q["x"][KNOTS - 1] - q["x"][0]
        for k in (1, 7, KNOTS - 1):
            j = KNOTS - 1 + k
            self.assertAlmostEqual(q["x"][j], q["x"][k] + distance)
            self.assertEqual(q["alpha_HL"][j], q["alpha_HR"][k])
            self.assertEqual(q["l_FR"][j], q["l_FL"][k])
        # The trot's diagonals: HL and FR in the first half, HR and FL in
        # the second, each for 15 of the 40 intervals.
        for leg, start in (("HL", 0.0), ("FR", 0.0), ("HR", 0.5),
                           ("FL", 0.5)):
            bars = self.module.stance_intervals(gait["vertical"][leg], 1.0)
            self.assertEqual(len(bars), 1, leg)
            self.assertAlmostEqual(bars[0][0], start, msg=leg)
            self.assertAlmostEqual(bars[0][1], 15 / 40, msg=leg)
        full = self.module.read_gait(self.full)
        self.assertEqual(len(full["t"]), KNOTS)

    def test_animation_has_a_frame_per_knot_of_the_stride(self):
        path = os.path.join(self.tmp, "animation.gif")
        result = plot_test_support.run_script(SCRIPT, "animate", path,
                                              self.half)
        self.assertEqual(result.returncode, 0, result.stderr)
        with Image.open(path) as gif:
            self.assertEqual(gif.n_frames, 2 * (KNOTS - 1))

    def test_ceres_gait_plot_runs_this_script_on_a_quadruped_result(self):
        # `ceres_gait plot DIR` ($CERES_GAIT_BINARY, set by ctest) picks
        # the script by the result's model; a model name that is not a
        # string falls through to the generic plot's one-line error.
        directory = os.path.join(self.tmp, "dispatch")
        write_result(directory, 1.5, "trot")
        scripts = os.path.dirname(SCRIPT)
        run = plot_test_support.run_ceres_gait_plot(directory, scripts)
        if run is None:
            self.skipTest("CERES_GAIT_BINARY is not set")
        self.assertEqual(run.returncode, 0, run.stderr)
        for name in ("quadruped_stick_figures.png", "quadruped_footfalls.svg",
                     "animation.gif"):
            self.assertIn(os.path.join(directory, name), run.stdout.split())
        path = os.path.join(directory, "result.json")
        with open(path) as f:
            root = json.load(f)
        root["model"]["name"] = 7
        with open(path, "w") as f:
            json.dump(root, f)
        run = plot_test_support.run_ceres_gait_plot(directory, scripts)
        self.assertEqual(run.returncode, 2, run.stderr)
        self.assertEqual(len(run.stderr.strip().splitlines()), 1, run.stderr)

    def test_a_biped_result_is_refused_in_one_line(self):
        biped = os.path.join(self.tmp, "biped")
        write_biped_result(biped, 0.5, "walking")
        result = plot_test_support.run_script(
            SCRIPT, "gait", os.path.join(self.tmp, "never"), biped)
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)
        self.assertIn("not a planar quadruped", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "never")))


if __name__ == "__main__":
    unittest.main()
