#!/usr/bin/env python3
"""Tests of scripts/plot_sweep.py.

Builds a synthetic speed-sweep directory (sweep.json and one synthetic biped
result per point, from plot_biped_test.write_result), runs the script as a
subprocess and checks the figures and animations it writes: Figs. 8 and 9
name every gait, Figs. 6 and 7 are drawn per scheme, and each GIF loops with
one frame per knot of the full stride and frames that differ (the legs
move). A quadruped sweep gets its stick figures and footfall diagrams.
Also the shooting references of a refined sweep in Fig. 8, the
choice of the three speeds shown and the errors for missing or malformed
input.

Run with
  /usr/bin/python3 -m unittest tests/scripts/plot_sweep_test.py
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
from plot_biped_test import KNOTS, write_result  # noqa: E402
from plot_quadruped_test import (  # noqa: E402
    write_result as write_quadruped_result)
from plot_test_support import png_size  # noqa: E402
from PIL import Image, ImageChops  # noqa: E402

SCRIPT = os.path.normpath(
    os.path.join(HERE, "..", "..", "scripts", "plot_sweep.py"))
GAITS = ((0.3, "walking", 0.2, 0.0), (0.5, "walking", 0.15, 0.0),
         (0.7, "elastic_walking", 0.03, 0.0), (0.9, "running", 0.0, 0.3))


def write_sweep(directory):
    points = []
    for scheme in ("backward_euler", "partial_trapezoid"):
        for speed, label, double_support, flight in GAITS:
            relative = f"{scheme}/v{speed}/up"
            write_result(os.path.join(directory, relative), speed, label)
            stride = 2.0
            points.append({
                "scheme": scheme, "speed": speed, "knots": KNOTS,
                "usable": True, "message": "", "cost_of_transport": speed / 4,
                "positive_work": speed / 2, "stride_time": stride,
                "stride_length": speed * stride,
                "gait": {"label": label,
                         "double_support_fraction": double_support,
                         "flight_fraction": flight,
                         "double_support_time": double_support * stride,
                         "flight_time": flight * stride, "humps": 2},
                "solve_time_s": 1.0, "start": "up", "directory": relative,
                "candidates": []})
    with open(os.path.join(directory, "sweep.json"), "w") as f:
        json.dump({"problem": "biped", "parameter": "speed",
                   "wall_time_s": 1.0, "points": points, "transitions": {}},
                  f)


def grid_label(module, sweep_dir):
    """The grid name plot_sweep gives the first scheme's points."""
    return module.grid_name(next(iter(module.read_sweep(sweep_dir).values())))


class PlotSweepTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_sweep_")
        cls.sweep = os.path.join(cls.tmp, "sweep")
        write_sweep(cls.sweep)
        cls.result = plot_test_support.run_script(SCRIPT, cls.sweep)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_writes_figures_8_and_9_naming_every_gait(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        written = self.result.stdout.split()
        for base in ("fig8_cost_of_transport", "fig9_support_and_flight"):
            png = os.path.join(self.sweep, base + ".png")
            svg = os.path.join(self.sweep, base + ".svg")
            self.assertIn(png, written)
            self.assertIn(svg, written)
            width, height = png_size(png)
            self.assertGreaterEqual(width, 1000)
            self.assertGreaterEqual(height, 400)
        with open(os.path.join(self.sweep, "fig8_cost_of_transport.svg"),
                  encoding="utf-8") as f:
            svg = f.read()
        for text in ("walking", "elastic_walking", "running",
                     "backward Euler", "partial trapezoidal"):
            self.assertTrue(text in svg, text)
        with open(os.path.join(self.sweep, "fig9_support_and_flight.svg"),
                  encoding="utf-8") as f:
            svg = f.read()
        for text in ("double support", "flight"):
            self.assertTrue(text in svg, text)

    def test_figures_6_and_7_per_scheme_at_three_speeds(self):
        for scheme in ("backward_euler", "partial_trapezoid"):
            for base in ("fig6_stick_figures", "fig7_vertical_forces"):
                path = os.path.join(self.sweep, scheme, base + ".svg")
                with open(path, encoding="utf-8") as f:
                    svg = f.read()
                # The middle walking speed (of 0.3 and 0.5: 0.5), the
                # elastic walk and the run.
                for text in ("v = 0.50", "v = 0.70", "v = 0.90"):
                    self.assertTrue(text in svg, f"{text} not in {path}")
                self.assertFalse("v = 0.30" in svg, path)

    def test_animations_loop_through_the_full_stride(self):
        directory = os.path.join(self.sweep, "partial_trapezoid")
        names = sorted(n for n in os.listdir(directory) if n.endswith(".gif"))
        self.assertEqual(names, ["animation_v0.5_walking.gif",
                                 "animation_v0.7_elastic_walking.gif",
                                 "animation_v0.9_running.gif"])
        with Image.open(os.path.join(directory, names[0])) as image:
            # One frame per knot of the full stride but the last (it equals
            # the first one of the next stride).
            self.assertEqual(image.n_frames, 2 * KNOTS - 2)
            self.assertEqual(image.info.get("loop"), 0)
            image.seek(0)
            first = image.convert("RGB")
            image.seek(KNOTS // 2)
            middle = image.convert("RGB")
        # The legs move: the frames differ, and they are drawn (not blank).
        self.assertIsNotNone(ImageChops.difference(first, middle).getbbox())
        colours = first.getcolors(maxcolors=1 << 16)
        self.assertGreater(len(colours), 4)
        # No animation for the other scheme.
        self.assertFalse(any(n.endswith(".gif") for n in os.listdir(
            os.path.join(self.sweep, "backward_euler"))))

    def test_representative_points(self):
        module = plot_test_support.load_module("plot_sweep", SCRIPT)

        def points(labels):
            return [{"speed": 0.1 * (i + 1), "usable": True, "label": label}
                    for i, label in enumerate(labels)]

        chosen = module.representative_points(
            points(["walking"] * 3 + ["running"] * 2))
        # Middle walk (0.2), middle run (0.5), then the lowest speed (0.1).
        self.assertEqual([round(p["speed"], 3) for p in chosen],
                         [0.1, 0.2, 0.5])
        single = module.representative_points(points(["running"]))
        self.assertEqual(len(single), 1)

    def test_shooting_references_in_figure_8(self):
        # A refined sweep: the usable references of each gait are drawn as
        # one dashed line per prescribed sequence; a reference that is not
        # usable is left out, and a malformed one is named.
        module = plot_test_support.load_module("plot_sweep", SCRIPT)
        refined = os.path.join(self.tmp, "refined")
        shutil.copytree(self.sweep, refined, dirs_exist_ok=True)
        path = os.path.join(refined, "sweep.json")
        with open(path) as f:
            root = json.load(f)
        root["reference"] = [
            {"speed": speed, "gait": gait, "usable": usable,
             "cost_of_transport": cot}
            for speed, gait, usable, cot in (
                (0.3, "walking", True, 0.05), (0.3, "running", True, 0.10),
                (0.9, "walking", False, 0.50), (0.9, "running", True, 0.20))]
        with open(path, "w") as f:
            json.dump(root, f)
        references = module.read_references(refined)
        self.assertEqual(references, {"walking": [(0.3, 0.05)],
                                      "running": [(0.3, 0.10), (0.9, 0.20)]})
        written = module.per_scheme_figure(
            refined, module.read_sweep(refined), "fig8_cost_of_transport",
            "cost of transport",
            lambda axis, scheme, points: module.draw_cost_of_transport(
                axis, points, references))
        svg_path = os.path.join(refined, "fig8_cost_of_transport.svg")
        self.assertIn(svg_path, written)
        with open(svg_path, encoding="utf-8") as f:
            svg = f.read()
        for text in ("shooting, walking sequence",
                     "shooting, running sequence"):
            self.assertTrue(text in svg, text)
        root["reference"] = [{"gait": "walking"}]
        with open(path, "w") as f:
            json.dump(root, f)
        with self.assertRaises(module.InputError) as raised:
            module.read_references(refined)
        self.assertIn("reference[0].speed", str(raised.exception))

    def test_a_quadruped_sweep_gets_its_own_gait_figures(self):
        # The same sweep with quadruped results and labels: stick figures
        # and footfall diagrams in place of Figs. 6-7.
        quadruped = os.path.join(self.tmp, "quadruped")
        write_sweep(quadruped)
        path = os.path.join(quadruped, "sweep.json")
        with open(path) as f:
            sweep = json.load(f)
        labels = {"walking": "walk", "elastic_walking": "other",
                  "running": "trot"}
        for point in sweep["points"]:
            point["gait"]["label"] = labels[point["gait"]["label"]]
            write_quadruped_result(
                os.path.join(quadruped, point["directory"]), point["speed"],
                point["gait"]["label"])
        with open(path, "w") as f:
            json.dump(sweep, f)
        result = plot_test_support.run_script(SCRIPT, quadruped)
        self.assertEqual(result.returncode, 0, result.stderr)
        written = result.stdout.split()
        for scheme in ("backward_euler", "partial_trapezoid"):
            for base in ("quadruped_stick_figures", "quadruped_footfalls"):
                self.assertIn(os.path.join(quadruped, scheme, base + ".svg"),
                              written)
            self.assertFalse(os.path.exists(
                os.path.join(quadruped, scheme, "fig6_stick_figures.svg")))
        self.assertTrue(any(p.endswith(".gif") for p in written))
        with open(os.path.join(quadruped, "fig8_cost_of_transport.svg"),
                  encoding="utf-8") as f:
            svg = f.read()
        for text in ("walk", "trot", "other"):
            self.assertTrue(text in svg, text)

    def test_with_draws_another_grid_in_figure_8(self):
        other = os.path.join(self.tmp, "fine")
        write_sweep(other)
        path = os.path.join(other, "sweep.json")
        with open(path) as f:
            root = json.load(f)
        for point in root["points"]:
            point["knots"] = 100
            point["cost_of_transport"] *= 0.9
        with open(path, "w") as f:
            json.dump(root, f)
        out = os.path.join(self.tmp, "two_grids")
        module = plot_test_support.load_module("plot_sweep", SCRIPT)
        written = module.plot_speed_figures(
            self.sweep, out, module.read_sweep(self.sweep), [other])
        svg_path = os.path.join(out, "fig8_cost_of_transport.svg")
        self.assertIn(svg_path, written)
        with open(svg_path, encoding="utf-8") as f:
            svg = f.read()
        self.assertIn("N = 100", svg)
        self.assertIn(f"N = {KNOTS}", grid_label(module, self.sweep))
        result = plot_test_support.run_script(
            SCRIPT, self.sweep, "--out_dir=" + out,
            "--with=" + os.path.join(self.tmp, "nowhere"))
        self.assertEqual(result.returncode, 2)
        self.assertIn("nowhere", result.stderr)

    def test_missing_or_malformed_sweep(self):
        result = plot_test_support.run_script(
            SCRIPT, os.path.join(self.tmp, "nowhere"))
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)
        bad = os.path.join(self.tmp, "bad")
        os.makedirs(bad, exist_ok=True)
        with open(os.path.join(bad, "sweep.json"), "w") as f:
            json.dump({"parameter": "speed",
                       "points": [{"scheme": "backward_euler"}]}, f)
        result = plot_test_support.run_script(SCRIPT, bad)
        self.assertEqual(result.returncode, 2)
        self.assertIn("points[0]", result.stderr)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)


if __name__ == "__main__":
    unittest.main()
