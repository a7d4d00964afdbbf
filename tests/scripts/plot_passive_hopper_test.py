#!/usr/bin/env python3
"""Tests of scripts/plot_passive_hopper.py.

Builds a small synthetic comparison directory (2 schemes x 2 step lengths and
a piecewise closed-form analytic solution with a flight/stance pattern), runs
the script as a subprocess and checks the figures it writes, and checks the
errors for a missing or malformed input.

Run with
  /usr/bin/python3 -m unittest tests/scripts/plot_passive_hopper_test.py
or
  /usr/bin/python3 tests/scripts/plot_passive_hopper_test.py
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
    os.path.join(HERE, "..", "..", "scripts", "plot_passive_hopper.py"))

FIGURES = ("fig2_passive_trajectories.png", "fig2_passive_trajectories.svg",
           "fig3_passive_energy.png", "fig3_passive_energy.svg")

# Synthetic hopper (normalised units, Hopper1D defaults).
M_MB, M3, K, R_FOOT, L0, G = 0.95, 0.05, 10.0, 0.05, 1.0, 1.0
Y_APEX = 1.3
DURATION = 6.0
DROP = Y_APEX - (L0 + R_FOOT)            # flight height of the foot gap
T_FALL = math.sqrt(2.0 * DROP / G)       # apex to touchdown
V_IMPACT = G * T_FALL                    # touchdown speed
T_STANCE = math.pi / math.sqrt(K / M_MB)  # half a stance oscillation
PERIOD = 2.0 * T_FALL + T_STANCE
LAMBDA_PEAK = 3.0
COMPRESSION = 0.3
E0 = M_MB * G * Y_APEX + M3 * G * (Y_APEX - L0)


def synthetic_state(t, energy_loss_per_impact=0.5 * M3 * V_IMPACT ** 2):
    """A closed-form hop: ballistic flight from the apex, a half-sine stance,
    ballistic flight back to the apex, repeated. Not the exact dynamics, but
    the same pattern of phases, jumps and magnitudes."""
    cycle, tau = divmod(t, PERIOD)
    impacts = int(cycle) + (1 if tau >= T_FALL else 0)
    energy = E0 - impacts * energy_loss_per_impact
    if tau < T_FALL:  # falling
        y = Y_APEX - 0.5 * G * tau ** 2
        yd = -G * tau
        return dict(y=y, l=L0, yd=yd, ld=0.0, foot_gap=y - L0 - R_FOOT,
                    foot_velocity=yd, lambda_y=0.0, energy=energy,
                    in_contact=0)
    if tau < T_FALL + T_STANCE:  # stance
        s = (tau - T_FALL) / T_STANCE
        y = L0 + R_FOOT - COMPRESSION * math.sin(math.pi * s)
        yd = -COMPRESSION * math.pi / T_STANCE * math.cos(math.pi * s)
        return dict(y=y, l=y - R_FOOT, yd=yd, ld=yd, foot_gap=0.0,
                    foot_velocity=0.0,
                    lambda_y=LAMBDA_PEAK * math.sin(math.pi * s),
                    energy=energy, in_contact=1)
    tau_up = tau - T_FALL - T_STANCE  # rising
    y = L0 + R_FOOT + V_IMPACT * tau_up - 0.5 * G * tau_up ** 2
    yd = V_IMPACT - G * tau_up
    return dict(y=y, l=L0, yd=yd, ld=0.0, foot_gap=y - L0 - R_FOOT,
                foot_velocity=yd, lambda_y=0.0, energy=energy, in_contact=0)


def write_analytic_csv(path):
    columns = ("t", "y", "l", "yd", "ld", "foot_gap", "foot_velocity",
               "lambda_y", "energy", "in_contact")
    times = [DURATION * i / 1200 for i in range(1201)]
    # Both sides of every touchdown at the same t.
    touchdowns = []
    t_td = T_FALL
    while t_td < DURATION:
        touchdowns.append(t_td)
        t_td += PERIOD
    lines = [",".join(columns)]

    def row(t, state):
        return ",".join([repr(t)] + [repr(float(state[c])) if c != "in_contact"
                                     else str(state[c]) for c in columns[1:]])

    events = sorted(touchdowns)
    for t in sorted(set(times) | set(events)):
        if t in events:
            before = synthetic_state(t - 1e-12)
            before["foot_gap"] = 0.0
            lines.append(row(t, before))
        lines.append(row(t, synthetic_state(t)))
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


def write_run(directory, scheme, h, usable):
    """A synthetic discrete run: the analytic state at the knots, with a
    scheme-dependent energy drift and y error, and an impact spike of the
    interval-average force (impulse / h) at the first stance knot."""
    n = int(round(DURATION / h))
    t = [k * h for k in range(n + 1)]
    drift = 0.2 if scheme == "backward_euler" else 0.01
    q, qd, lam, energy, tau = [], [], [], [], []
    previous_contact = 0
    for k, tk in enumerate(t):
        s = synthetic_state(tk)
        damping = 1.0 - drift * tk / DURATION
        y = L0 + R_FOOT + (s["y"] - L0 - R_FOOT) * damping
        q.append([y, y - s["foot_gap"] - R_FOOT, 0.0])
        qd.append([s["yd"], s["yd"] - s["foot_velocity"], 0.0])
        force = s["lambda_y"]
        if s["in_contact"] and not previous_contact:
            force += M3 * V_IMPACT / h * 40.0  # far off the axis limit
        previous_contact = s["in_contact"]
        lam.append([force if k > 0 else 0.0])
        energy.append(s["energy"] * damping)
        tau.append([None] if k == 0 else [0.0])
    energy[-1] = None  # a non-finite value, written as null
    name = f"{scheme}_h{h:g}"
    os.makedirs(os.path.join(directory, name))
    result = {
        "scheme": scheme, "h": h, "knots": n + 1, "usable": usable,
        "model": {"name": "hopper1d", "coordinates": ["y", "l", "u_l"],
                  "inputs": ["tau_l"], "contact_forces": ["lambda_y"],
                  "parameters": {"m_mb": M_MB, "m3": M3, "k_l": K,
                                 "zeta_l": 0.0, "r_foot": R_FOOT,
                                 "m_r": 2.4, "l0": L0, "g": G}},
        "trajectory": {"t": t, "q": q, "qd": qd, "tau": tau, "lambda": lam,
                       "energy": energy},
    }
    with open(os.path.join(directory, name, "result.json"), "w",
              encoding="utf-8") as f:
        json.dump(result, f)
    return {"scheme": scheme, "h": h, "directory": name, "usable": usable,
            "max_y_error": 0.01, "final_energy_ratio": 0.9}


def build_comparison(directory):
    write_analytic_csv(os.path.join(directory, "analytic.csv"))
    runs = [
        write_run(directory, "backward_euler", 0.2, False),
        write_run(directory, "backward_euler", 0.1, True),
        write_run(directory, "partial_trapezoid", 0.2, True),
        write_run(directory, "partial_trapezoid", 0.1, True),
    ]
    with open(os.path.join(directory, "comparison.json"), "w",
              encoding="utf-8") as f:
        json.dump({"problem": "hopper_passive", "duration": DURATION,
                   "analytic_csv": "analytic.csv", "runs": runs}, f)






def run_script(*args):
    return plot_test_support.run_script(SCRIPT, *args)


def load_module():
    return plot_test_support.load_module("plot_passive_hopper", SCRIPT)


class PlotPassiveHopperTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="plot_passive_hopper_")
        cls.dir = os.path.join(cls.tmp, "comparison")
        os.makedirs(cls.dir)
        build_comparison(cls.dir)
        cls.result = run_script(cls.dir)

    @classmethod
    def tearDownClass(cls):
        if os.environ.get("KEEP_PLOTS"):  # for looking at the figures
            print(f"\nplots kept in {cls.dir}", file=sys.stderr)
        else:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_code_and_printed_paths(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        printed = self.result.stdout.split()
        self.assertEqual(sorted(os.path.basename(p) for p in printed),
                         sorted(FIGURES))
        for path in printed:
            self.assertTrue(os.path.isfile(path), path)

    def test_files_exist(self):
        for name in FIGURES:
            path = os.path.join(self.dir, name)
            self.assertTrue(os.path.isfile(path), path)
            self.assertGreater(os.path.getsize(path), 10000, path)
        self.assertEqual([n for n in os.listdir(self.dir)
                          if n.endswith(".tmp")], [])

    def test_pngs_are_valid_and_large_enough(self):
        for name in FIGURES:
            if not name.endswith(".png"):
                continue
            width, height = png_size(os.path.join(self.dir, name))
            self.assertGreaterEqual(width, 800, name)
            self.assertGreaterEqual(height, 600, name)
            self.assertLessEqual(width, 10000, name)
            self.assertLessEqual(height, 10000, name)

    def test_svgs_parse_as_xml(self):
        for name in FIGURES:
            if not name.endswith(".svg"):
                continue
            root = ET.parse(os.path.join(self.dir, name)).getroot()
            self.assertTrue(root.tag.endswith("svg"), root.tag)

    def test_svg_text_has_labels(self):
        # Matplotlib writes text as glyph paths but keeps it in comments.
        with open(os.path.join(self.dir, "fig2_passive_trajectories.svg"),
                  encoding="utf-8") as f:
            svg = f.read()
        for text in ("Backward Euler", "Partial trapezoidal", "not usable"):
            self.assertIn(text, svg)

    def test_help(self):
        result = run_script("--help")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("DIR", result.stdout)

    def _assert_one_line_error(self, result):
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        lines = result.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, result.stderr)
        self.assertIn("error", lines[0])
        self.assertEqual(result.stdout, "")

    def test_missing_directory(self):
        missing = os.path.join(self.tmp, "does_not_exist")
        result = run_script(missing)
        self._assert_one_line_error(result)
        self.assertIn("does_not_exist", result.stderr)

    def test_missing_comparison_json(self):
        with tempfile.TemporaryDirectory() as empty:
            self._assert_one_line_error(run_script(empty))

    def test_malformed_comparison_json(self):
        cases = ('{"runs": [', '[1, 2]', '{"duration": 6.0}',
                 '{"duration": 6.0, "runs": [{"scheme": "backward_euler"}]}')
        for text in cases:
            with self.subTest(text=text), tempfile.TemporaryDirectory() as d:
                with open(os.path.join(d, "comparison.json"), "w",
                          encoding="utf-8") as f:
                    f.write(text)
                self._assert_one_line_error(run_script(d))

    def test_reference_h_selection(self):
        module = load_module()
        self.assertEqual(module.pick_reference_h([0.2, 0.1, 0.05]), 0.1)
        self.assertEqual(module.pick_reference_h([0.2, 0.1000000000001]),
                         0.1000000000001)
        self.assertEqual(module.pick_reference_h([0.5, 0.2, 0.025]), 0.025)
        self.assertEqual(module.pick_reference_h([0.15, 0.05]), 0.05)
        self.assertIsNone(module.pick_reference_h([]))


if __name__ == "__main__":
    unittest.main()
