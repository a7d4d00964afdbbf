#!/usr/bin/env python3
"""End-to-end tests of `ceres_gait report DIR` (scripts/report.py) in a real
headless browser.

Makes one directory of each kind: a solve of hopper_hop, the saved biped
result tests/data/biped_walk_n16_result.json (`ceres_gait solve biped
--knots=16 --speed=0.5`: a walk, solved once because a biped solve takes
minutes), a synthetic speed sweep (tests/scripts/plot_sweep_test.py), an
apex sweep of hopper_hop at two heights and a passive comparison at two time
steps, and a synthetic gait atlas (tests/scripts/plot_atlas_test.py). For
each it runs `ceres_gait report`, loads report.html in headless
Chromium (--dump-dom after 3 s of virtual time, and a 1200x2000 screenshot)
and checks: the page is self-contained (no external resource), no script
error was caught (#page-errors, the console log), the table values of the
JSON file are on the page, the figures are embedded PNGs, the animation has
more than one frame and has shown more than one (it plays), and the
screenshot is a PNG that is not blank. Also the errors: a directory with no
result, a malformed result.json and no directory at all exit 2 with one line
naming what is missing and write nothing.

The binary is $CERES_GAIT_BINARY (set by ctest); Chromium is `chromium` on
the PATH (scripts/setup.sh installs it), else the test is skipped (exit 77).
Screenshots are kept in $CERES_GAIT_REPORT_SCREENSHOTS when it is set.

Run with
  CERES_GAIT_BINARY=build/ceres_gait /usr/bin/python3 \\
      tests/scripts/report_test.py
"""

import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
from plot_atlas_test import write_atlas  # noqa: E402
from plot_sweep_test import write_sweep  # noqa: E402
from PIL import Image, ImageStat  # noqa: E402

SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
BIPED_RESULT = os.path.join(SOURCE, "tests", "data",
                            "biped_walk_n16_result.json")
BINARY = os.environ.get("CERES_GAIT_BINARY", "")
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
SKIP = 77
# Chromium must not read or write the user's profile.
BROWSER_FLAGS = ["--headless", "--disable-gpu", "--no-sandbox",
                 "--no-first-run", "--disable-extensions",
                 "--enable-logging=stderr", "--v=0"]


def run_tool(*args):
    env = dict(os.environ)
    env["MPLCONFIGDIR"] = tempfile.mkdtemp(prefix="mplconfig-")
    try:
        return subprocess.run([BINARY] + list(args), capture_output=True,
                              text=True, timeout=600, env=env)
    finally:
        shutil.rmtree(env["MPLCONFIGDIR"], ignore_errors=True)


def browser(page, *flags):
    """Chromium on `page` with a profile of its own; (stdout, stderr)."""
    with tempfile.TemporaryDirectory(prefix="chromium-") as profile:
        done = subprocess.run(
            [CHROMIUM] + BROWSER_FLAGS + [f"--user-data-dir={profile}"]
            + list(flags) + ["file://" + os.path.abspath(page)],
            capture_output=True, text=True, timeout=300)
    return done.stdout, done.stderr


class Dom(html.parser.HTMLParser):
    """The loaded page's text, its animation elements' attributes, its
    error box and its embedded and external resources."""

    def __init__(self):
        super().__init__()
        self.text = []
        self.animations = []
        self.errors = None
        self.in_errors = False
        self.images = 0
        self.external = []
        self.skip = 0

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag in ("script", "style"):
            self.skip += 1
        if "gait-animation" in (attrs.get("class") or "").split():
            self.animations.append(attrs)
        if attrs.get("id") == "page-errors":
            self.errors = attrs
            self.errors["text"] = ""
            self.in_errors = True
        for key in ("src", "href"):
            value = attrs.get(key) or ""
            if value.startswith("data:image/png;base64,"):
                self.images += 1
            elif value and not value.startswith("#"):
                self.external.append(value)
        if tag == "link":
            self.external.append(str(attrs))

    def handle_endtag(self, tag):
        if tag in ("script", "style"):
            self.skip -= 1
        if tag == "div":
            self.in_errors = False

    def handle_data(self, data):
        if self.in_errors:
            self.errors["text"] += data
        if not self.skip:
            self.text.append(data)


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="ceres_gait_report_test-")
        cls.shots = os.environ.get("CERES_GAIT_REPORT_SCREENSHOTS",
                                   os.path.join(cls.work, "screenshots"))
        os.makedirs(cls.shots, exist_ok=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.work, name)

    def solve(self, *args):
        done = run_tool(*args)
        self.assertIn(done.returncode, (0, 1), done.stdout + done.stderr)

    def load(self, directory, name):
        """Reports `directory`, loads the page: the parsed DOM; checks what
        every page must satisfy."""
        done = run_tool("report", directory)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        page = os.path.join(directory, "report.html")
        self.assertEqual(done.stdout.strip(), page)
        with open(page, encoding="utf-8") as f:
            source = f.read()
        self.assertNotIn("Traceback", source)
        dom_text, log = browser(page, "--virtual-time-budget=3000",
                                "--dump-dom")
        dom = Dom()
        dom.feed(dom_text)
        text = " ".join(" ".join(dom.text).split())
        self.assertIsNotNone(dom.errors, "no #page-errors box")
        self.assertEqual(dom.errors["text"].strip(), "", dom.errors)
        self.assertEqual(dom.errors.get("data-count"), "0")
        console = [line for line in log.splitlines() if "CONSOLE" in line]
        self.assertEqual(console, [], "console messages")
        self.assertEqual(dom.external, [], "the page loads other files")
        self.assertNotRegex(text, r"(?i)\b(traceback|exception)\b")
        self.assertRegex(text, r"ceres_gait (result|speed sweep|"
                               r"apex_height sweep|atlas|comparison)")
        shot = os.path.join(self.shots, f"{name}.png")
        browser(page, "--virtual-time-budget=2000", f"--screenshot={shot}",
                "--window-size=1200,2000", "--hide-scrollbars")
        with Image.open(shot) as image:
            self.assertEqual(image.format, "PNG")
            self.assertEqual(image.size, (1200, 2000))
            grey = image.convert("L")
            self.assertGreater(ImageStat.Stat(grey).stddev[0], 10.0,
                               f"{shot} is blank")
            self.assertGreater(len(grey.getcolors(256) or []), 20)
        return dom, text

    def assert_animated(self, dom, count=1):
        self.assertGreaterEqual(len(dom.animations), count)
        for attrs in dom.animations:
            frames = int(attrs["data-frames"])
            shown = int(attrs["data-frames-shown"])
            self.assertGreater(frames, 1, attrs)
            self.assertGreater(shown, 1, f"the animation did not play: "
                                         f"{attrs}")

    def test_hopper_result(self):
        directory = self.path("hopper_hop")
        self.solve("solve", "hopper_hop", f"--output_dir={directory}")
        with open(os.path.join(directory, "result.json")) as f:
            result = json.load(f)
        dom, text = self.load(directory, "hopper_hop")
        self.assert_animated(dom)
        self.assertEqual(int(dom.animations[0]["data-frames"]),
                         result["knots"])
        self.assertIn(f"{result['metrics']['positive_work']:.6g}", text)
        self.assertIn(result["gait"]["label"], text)
        self.assertIn("Homotopy stages", text)
        self.assertIn(result["stages"][-1]["ceres_termination"], text)
        self.assertGreaterEqual(dom.images, 1)  # Fig. 4

    def test_biped_result(self):
        directory = self.path("biped")
        os.makedirs(directory)
        shutil.copy(BIPED_RESULT, os.path.join(directory, "result.json"))
        with open(BIPED_RESULT) as f:
            result = json.load(f)
        dom, text = self.load(directory, "biped")
        self.assert_animated(dom)
        # The full stride: the half stride and its mirror, the last knot
        # being the first of the next stride.
        self.assertEqual(int(dom.animations[0]["data-frames"]),
                         2 * (result["knots"] - 1))
        self.assertIn(f"{result['metrics']['cost_of_transport']:.6g}", text)
        self.assertIn("walking", text)
        self.assertIn("footfall_order", text)
        self.assertIn(f"{result['problem']['half_stride']['speed']:g}", text)
        self.assertGreaterEqual(dom.images, 2)  # Figs. 6 and 7

    def test_speed_sweep(self):
        directory = self.path("speed_sweep")
        write_sweep(directory)
        with open(os.path.join(directory, "sweep.json")) as f:
            sweep = json.load(f)
        dom, text = self.load(directory, "speed_sweep")
        self.assert_animated(dom, 3)
        for point in sweep["points"]:
            self.assertIn(f"{point['cost_of_transport']:.6g}", text)
        for label in ("walking", "elastic_walking", "running"):
            self.assertIn(label, text)
        self.assertGreaterEqual(dom.images, 2)  # Figs. 8 and 9

    def test_atlas(self):
        directory = self.path("atlas")
        write_atlas(directory)
        with open(os.path.join(directory, "atlas.json")) as f:
            atlas = json.load(f)
        dom, text = self.load(directory, "atlas")
        for point in atlas["points"]:
            if point["usable"]:
                self.assertIn(f"{point['cost_of_transport']:.6g}", text)
        for label in ("walking", "running", "k_l = 5", "k_l = 20"):
            self.assertIn(label, text)
        self.assertGreaterEqual(dom.images, 2)  # the gait and COT maps

    def test_apex_sweep(self):
        directory = self.path("apex_sweep")
        self.solve("sweep", "hopper_hop", "--apex_heights=1.25:1.3:0.05",
                   "--schemes=backward_euler", f"--output_dir={directory}")
        with open(os.path.join(directory, "sweep.json")) as f:
            sweep = json.load(f)
        dom, text = self.load(directory, "apex_sweep")
        for point in sweep["points"]:
            self.assertIn(f"{point['positive_work']:.6g}", text)
        self.assertGreaterEqual(dom.images, 1)  # Fig. 5

    def test_comparison(self):
        directory = self.path("comparison")
        self.solve("compare", "hopper_passive", "--time_steps=0.2,0.1",
                   f"--output_dir={directory}")
        with open(os.path.join(directory, "comparison.json")) as f:
            comparison = json.load(f)
        dom, text = self.load(directory, "comparison")
        self.assertEqual(len(comparison["runs"]), 4)
        for run in comparison["runs"]:
            self.assertIn(f"{run['max_height_error']:.6g}", text)
        self.assertGreaterEqual(dom.images, 2)  # Figs. 2 and 3

    def test_nothing_to_report(self):
        empty = self.path("empty")
        os.makedirs(empty)
        done = run_tool("report", empty)
        self.assertEqual(done.returncode, 2)
        self.assertEqual(len(done.stderr.strip().splitlines()), 1,
                         done.stderr)
        self.assertIn("result.json", done.stderr)
        self.assertEqual(os.listdir(empty), [])

        malformed = self.path("malformed")
        os.makedirs(malformed)
        with open(os.path.join(malformed, "result.json"), "w") as f:
            f.write("{")
        done = run_tool("report", malformed)
        self.assertEqual(done.returncode, 2)
        self.assertIn("malformed result.json", done.stderr)
        self.assertEqual(os.listdir(malformed), ["result.json"])

        done = run_tool("report", self.path("missing"))
        self.assertEqual(done.returncode, 2)
        self.assertRegex(done.stderr, re.escape(self.path("missing")) +
                         " is not a directory")
        self.assertFalse(os.path.exists(self.path("missing")))

        done = run_tool("report")
        self.assertEqual(done.returncode, 2)
        self.assertIn("exactly one DIR", done.stderr)


if __name__ == "__main__":
    if not BINARY or not os.access(BINARY, os.X_OK):
        print("report_test: set CERES_GAIT_BINARY to the ceres_gait binary",
              file=sys.stderr)
        sys.exit(2)
    if CHROMIUM is None:
        print("SKIP: report_test needs chromium (scripts/setup.sh installs "
              "it)")
        sys.exit(SKIP)
    unittest.main()
