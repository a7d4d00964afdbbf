#!/usr/bin/env python3
"""Tests of scripts/plot_biped.py.

Builds synthetic half-stride biped results in a temporary directory, runs the
script as a subprocess and checks the figures it writes, checks the mirrored
completion of the stride on the script's reader, and checks the errors for
missing or malformed inputs.

Run with
  /usr/bin/python3 -m unittest tests/scripts/plot_biped_test.py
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
    os.path.join(HERE, "..", "..", "scripts", "plot_biped.py"))
COORDINATES = ["x", "y", "phi", "alpha_L", "l_L", "alpha_R", "l_R",
               "u_alphaL", "u_lL", "u_alphaR", "u_lR"]
FORCES = ["lambda_xL", "lambda_yL", "lambda_xR", "lambda_yR"]
KNOTS = 21


def write_result(directory, speed, label):
    """A legs-crossing half stride: the left foot loaded on the first
    intervals, the right foot on the last ones."""
    h = 0.05
    q, lam, t = [], [], []
    for k in range(KNOTS):
        s = k / (KNOTS - 1)
        alpha = 0.3 * math.sin(math.pi * s)
        q.append([speed * k * h, 1.0, 0.0, -alpha, 1.0, alpha, 1.0,
                  -alpha, 0.0, alpha, 0.0])
        left = math.sin(math.pi * (0.5 + 0.5 * s)) if s < 0.6 else 0.0
        right = math.sin(math.pi * 0.5 * s) if s > 0.4 else 0.0
        lam.append([0.0, left, 0.0, right])
        t.append(k * h)
    root = {
        "problem": {"name": "biped", "half_stride": {"speed": speed}},
        "model": {"name": "planar_biped", "coordinates": COORDINATES,
                  "contact_forces": FORCES,
                  "parameters": {"r_foot": 0.05}},
        "scheme": "backward_euler", "knots": KNOTS, "h": h, "usable": True,
        "metrics": {"cost_of_transport": 0.123},
        "gait": {"label": label},
        "trajectory": {"t": t, "q": q, "lambda": lam},
    }
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "result.json"), "w") as f:
        json.dump(root, f)


def run_script(*args):
    return plot_test_support.run_script(SCRIPT, *args)


def load_module():
    return plot_test_support.load_module("plot_biped", SCRIPT)


class PlotBipedTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_biped_")
        cls.dirs = []
        for speed, label in ((0.3, "walking"), (0.65, "elastic_walking"),
                             (1.0, "running")):
            d = os.path.join(cls.tmp, f"v{speed}")
            write_result(d, speed, label)
            cls.dirs.append(d)
        cls.out = os.path.join(cls.tmp, "figures")
        cls.result = run_script("gait", cls.out, *cls.dirs)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_writes_both_figures(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        expected = [os.path.join(self.out, f"{base}.{ext}")
                    for base in ("fig6_stick_figures", "fig7_vertical_forces")
                    for ext in ("png", "svg")]
        self.assertEqual(sorted(self.result.stdout.split()), sorted(expected))
        for path in expected:
            self.assertGreater(os.path.getsize(path), 10000, path)
        for path in expected[::2]:
            width, height = png_size(path)
            self.assertGreaterEqual(width, 600)
            self.assertGreaterEqual(height, 600)
        for path in expected[1::2]:
            root = ET.parse(path).getroot()
            self.assertTrue(root.tag.endswith("svg"))
            with open(path, encoding="utf-8") as f:
                svg = f.read()
            for text in ("walking", "elastic_walking", "running", "v = 0.65"):
                self.assertIn(text, svg)

    def test_full_stride_is_the_mirrored_half(self):
        module = load_module()
        gait = module.read_gait(self.dirs[0])
        n = 2 * KNOTS - 1
        self.assertEqual(len(gait["t"]), n)
        self.assertAlmostEqual(gait["t"][-1], 2 * 0.05 * (KNOTS - 1))
        # x keeps advancing at the speed through the mirrored half.
        for k in range(n):
            self.assertAlmostEqual(gait["q"]["x"][k], 0.3 * 0.05 * k)
        # The legs swap: alpha_L of knot N-1+k is alpha_R of knot k.
        for k in range(1, KNOTS):
            self.assertAlmostEqual(gait["q"]["alpha_L"][KNOTS - 1 + k],
                                   gait["q"]["alpha_R"][k])
        # So do the forces: the left foot's second half is the right foot's
        # first half.
        left, right = gait["vertical"]
        self.assertEqual(len(left), n - 1)
        for j in range(KNOTS - 1):
            self.assertEqual(left[KNOTS - 1 + j], right[j])
            self.assertEqual(right[KNOTS - 1 + j], left[j])

    def test_ceres_gait_plot_draws_a_full_stride_biped(self):
        # `ceres_gait plot DIR` ($CERES_GAIT_BINARY, set by ctest) picks
        # the script by the result's model, so a full-stride biped result
        # is drawn by this script as a half stride is (it went to the
        # hopper's script, which refused it).
        directory = os.path.join(self.tmp, "full_stride")
        write_result(directory, 0.3, "walking")
        path = os.path.join(directory, "result.json")
        with open(path) as f:
            root = json.load(f)
        root["problem"] = {"name": "biped_full", "full_stride": {"speed": 0.3}}
        with open(path, "w") as f:
            json.dump(root, f)
        run = plot_test_support.run_ceres_gait_plot(directory,
                                                    os.path.dirname(SCRIPT))
        if run is None:
            self.skipTest("CERES_GAIT_BINARY is not set")
        self.assertEqual(run.returncode, 0, run.stderr)
        for name in ("fig6_stick_figures.png", "fig7_vertical_forces.svg",
                     "animation.gif"):
            self.assertIn(os.path.join(directory, name), run.stdout.split())

    def test_missing_result_directory(self):
        result = run_script("gait", self.out,
                            os.path.join(self.tmp, "nowhere"))
        self.assertEqual(result.returncode, 2)
        self.assertIn("result.json not found", result.stderr)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)

    def test_not_a_biped(self):
        d = os.path.join(self.tmp, "hopper")
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "result.json"), "w") as f:
            json.dump({"model": {"coordinates": ["y", "l", "u_l"],
                                 "contact_forces": ["lambda_y"]}}, f)
        result = run_script("gait", self.out, d)
        self.assertEqual(result.returncode, 2)
        self.assertIn("not a planar biped", result.stderr)

    def test_no_arguments(self):
        result = run_script()
        self.assertEqual(result.returncode, 2)


if __name__ == "__main__":
    unittest.main()
