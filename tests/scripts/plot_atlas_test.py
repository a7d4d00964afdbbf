#!/usr/bin/env python3
"""Tests of scripts/plot_atlas.py.

Builds a synthetic atlas.json (3 stiffnesses x 4 speeds, walking below a
transition speed that grows with the stiffness, running above; one point
not usable), runs the script as a subprocess and checks the two figures:
both written as PNG and SVG, the gait map names every gait and transition,
the cell of a walking point is drawn in the walking colour and the
unusable point's cell is left blank. `ceres_gait plot` on the directory
runs this script. Also the errors for a missing or malformed atlas.

Run with
  /usr/bin/python3 -m unittest tests/scripts/plot_atlas_test.py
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
from plot_test_support import png_size  # noqa: E402

SCRIPTS = os.path.normpath(os.path.join(HERE, "..", "..", "scripts"))
SCRIPT = os.path.join(SCRIPTS, "plot_atlas.py")
SPEEDS = (0.25, 0.5, 0.75, 1.0)
VALUES = (5.0, 10.0, 20.0)


def transition_speed(value):
    """Walking below, running above: 0.375 at k_l = 5, 0.625 above."""
    return 0.375 if value < 10 else 0.625


def write_atlas(directory):
    os.makedirs(directory, exist_ok=True)
    points, transitions = [], []
    for value in VALUES:
        for speed in SPEEDS:
            label = "walking" if speed < transition_speed(value) else "running"
            usable = not (value == 20.0 and speed == 1.0)
            points.append({"value": value, "scheme": "backward_euler",
                           "speed": speed, "usable": usable, "label": label,
                           "cost_of_transport": 0.05 + 0.1 * speed,
                           "double_support_fraction": 0.1,
                           "flight_fraction": 0.0, "humps": 2,
                           "directory": "x"})
        below = max(s for s in SPEEDS if s < transition_speed(value))
        above = min(s for s in SPEEDS if s > transition_speed(value))
        transitions.append({"value": value, "scheme": "backward_euler",
                            "from": "walking", "to": "running",
                            "speed_below": below, "speed_above": above,
                            "speed": 0.5 * (below + above)})
    with open(os.path.join(directory, "atlas.json"), "w") as f:
        json.dump({"problem": "biped", "parameter": "k_l",
                   "problem_value": 10.0, "wall_time_s": 1.0, "rows": [],
                   "points": points, "transitions": transitions}, f)


class PlotAtlasTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_atlas_")
        cls.atlas = os.path.join(cls.tmp, "atlas")
        write_atlas(cls.atlas)
        cls.result = plot_test_support.run_script(SCRIPT, cls.atlas)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_writes_both_maps(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        written = self.result.stdout.split()
        for base in ("atlas_gaits", "atlas_cot"):
            for extension in ("png", "svg"):
                self.assertIn(
                    os.path.join(self.atlas, f"{base}.{extension}"), written)
            width, height = png_size(os.path.join(self.atlas, base + ".png"))
            self.assertGreaterEqual(width, 500)
            self.assertGreaterEqual(height, 400)
        with open(os.path.join(self.atlas, "atlas_gaits.svg"),
                  encoding="utf-8") as f:
            svg = f.read()
        for text in ("walking", "running", "k_l", "backward Euler"):
            self.assertIn(text, svg)

    def test_cells_take_the_gait_colour_and_unusable_cells_stay_blank(self):
        module = plot_test_support.load_module("plot_atlas", SCRIPT)
        import matplotlib.colors as mcolors
        import matplotlib.pyplot as plt
        _, _, schemes, transitions = module.read_atlas(self.atlas)
        figure, axes = plt.subplots()
        colours = {}

        def colour(point):
            rgba = mcolors.to_rgba(module.GAIT_COLOURS[point["label"]])
            colours[(point["value"], point["speed"])] = rgba
            return rgba
        module.draw_panel(axes, schemes["backward_euler"],
                          transitions["backward_euler"], "k_l", 10.0, colour)
        plt.close(figure)
        self.assertEqual(colours[(5.0, 0.25)],
                         mcolors.to_rgba(module.GAIT_COLOURS["walking"]))
        self.assertEqual(colours[(5.0, 0.5)],
                         mcolors.to_rgba(module.GAIT_COLOURS["running"]))
        # The unusable point is never coloured.
        self.assertNotIn((20.0, 1.0), colours)
        self.assertEqual(len(colours), len(VALUES) * len(SPEEDS) - 1)

    def test_cell_edges_lie_half_way(self):
        module = plot_test_support.load_module("plot_atlas", SCRIPT)
        self.assertEqual(list(module.cell_edges([5.0, 10.0, 20.0])),
                         [2.5, 7.5, 15.0, 25.0])

    def test_ceres_gait_plot_runs_this_script(self):
        result = plot_test_support.run_ceres_gait_plot(self.atlas, SCRIPTS)
        if result is None:
            self.skipTest("CERES_GAIT_BINARY is not set")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("atlas_cot.svg", result.stdout)

    def test_missing_or_malformed_atlas(self):
        result = plot_test_support.run_script(
            SCRIPT, os.path.join(self.tmp, "nowhere"))
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)
        bad = os.path.join(self.tmp, "bad")
        os.makedirs(bad, exist_ok=True)
        with open(os.path.join(bad, "atlas.json"), "w") as f:
            json.dump({"parameter": "k_l", "points": [
                {"value": 5, "scheme": "backward_euler", "speed": "fast",
                 "label": "walking"}]}, f)
        result = plot_test_support.run_script(SCRIPT, bad)
        self.assertEqual(result.returncode, 2)
        self.assertIn("points[0].speed", result.stderr)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)


if __name__ == "__main__":
    unittest.main()
