#!/usr/bin/env python3
"""Plot planar-quadruped gaits: stick figures, footfall diagrams, animation.

  plot_quadruped.py gait OUT_DIR RESULT_DIR [RESULT_DIR ...]
  plot_quadruped.py animate OUT_FILE.gif RESULT_DIR

Each RESULT_DIR holds the result.json of one `ceres_gait solve quadruped` or
`solve quadruped_symmetric`:

  problem.half_stride.speed or problem.full_stride.speed, scheme, knots,
  usable, gait.label, metrics.cost_of_transport, model.coordinates (x, y,
  phi, alpha_<leg>, l_<leg> for HL, HR, FL, FR), model.contact_forces
  (lambda_y<leg>), model.parameters.l1 and r_foot, trajectory.t, q, lambda

A half-stride result is completed into the full stride by its mirror: the
knots 1 .. N-1 again with the legs swapped (HL <-> HR, FL <-> FR), x
advanced by x_N - x_1 and t by the half-stride time, and the contact forces
of the second half those of the first with the feet swapped.

OUT_DIR/quadruped_stick_figures.png/.svg: one row per result, stick figures
of the full stride at their x position: the main body from hip to hip, each
leg from its hip (at -l1 or +l1 along the body) to its round foot, left legs
solid and right legs dashed, hind legs blue and front legs red, a leg thick
on the intervals where its foot carries a normal force above 1e-3 (the
contact threshold of ceres_gait/analysis/gait_analysis.h).
OUT_DIR/quadruped_footfalls.png/.svg: one panel per result, Hildebrand's
footfall diagram: a bar per leg over the fraction of the stride its foot
carries a normal force.

Animation (animate OUT_FILE.gif RESULT_DIR): the full stride as a looping
GIF, one frame per knot, one normalised time unit sqrt(l0/g) per second.

Exit status: 0 on success (the written paths are printed, one per line), 2
with a one-line message on stderr when the input is missing or malformed, 1
when the figures cannot be written.
"""

import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
_dont_write_bytecode = sys.dont_write_bytecode
sys.dont_write_bytecode = True
try:
    from plot_biped import (  # noqa: E402
        CONTACT_THRESHOLD, save, title, write_animation)
    from result_files import (  # noqa: E402
        ArgumentParser, InputError, check_trajectory_lengths, is_number,
        load_result, require_trajectory_keys, run_reporting_errors,
        trajectory_matrix, trajectory_vector)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode

LEGS = ("HL", "HR", "FL", "FR")
PARTNER = {"HL": "HR", "HR": "HL", "FL": "FR", "FR": "FL"}
HIP_SIDE = {"HL": -1.0, "HR": -1.0, "FL": 1.0, "FR": 1.0}
COLOURS = {"HL": "tab:blue", "HR": "tab:blue", "FL": "tab:red",
           "FR": "tab:red"}
STYLES = {"HL": "-", "HR": "--", "FL": "-", "FR": "--"}


def coordinate_names():
    names = ["x", "y", "phi"]
    for leg in LEGS:
        names += ["alpha_" + leg, "l_" + leg]
    return names


def model_fields(root, where):
    """(coordinates, forces, l1, r_foot) of the result's model."""
    model = root.get("model")
    if not isinstance(model, dict):
        raise InputError(f"{where}: model is missing")
    coordinates = model.get("coordinates")
    forces = model.get("contact_forces")
    if not isinstance(coordinates, list) or not isinstance(forces, list):
        raise InputError(f"{where}: model.coordinates or "
                         f"model.contact_forces is missing")
    for name in coordinate_names():
        if name not in coordinates:
            raise InputError(f"{where}: model.coordinates has no {name} "
                             f"(not a planar quadruped)")
    for leg in LEGS:
        if "lambda_y" + leg not in forces:
            raise InputError(f"{where}: model.contact_forces has no "
                             f"lambda_y{leg}")
    parameters = model.get("parameters", {})
    if not isinstance(parameters, dict):
        parameters = {}
    for name in ("l1", "r_foot"):
        if not is_number(parameters.get(name)):
            raise InputError(f"{where}: model.parameters.{name} is missing")
    return coordinates, forces, float(parameters["l1"]), float(
        parameters["r_foot"])


def read_gait(directory):
    """The full stride of one result: t, the coordinates (arrays over
    knots), the vertical force of each foot (arrays over intervals, element
    j acting on (t_j, t_{j+1}]), l1, r_foot and the labels."""
    root, where = load_result(directory)
    coordinates, forces, l1, r_foot = model_fields(root, where)
    traj = root.get("trajectory")
    if not isinstance(traj, dict):
        raise InputError(f"{where}: trajectory is missing")
    require_trajectory_keys(traj, ("t", "q", "lambda"), where)
    t = trajectory_vector(traj, "t", where)
    q = trajectory_matrix(traj, "q", len(coordinates), where)
    lam = trajectory_matrix(traj, "lambda", len(forces), where)
    check_trajectory_lengths(len(t), (q, lam), where)
    if len(t) < 2:
        raise InputError(f"{where}: fewer than 2 knots")
    column = {name: q[:, coordinates.index(name)]
              for name in coordinate_names()}
    vertical = {leg: lam[1:, forces.index("lambda_y" + leg)] for leg in LEGS}
    problem = root.get("problem", {})
    if not isinstance(problem, dict):
        problem = {}
    stride = problem.get("half_stride", problem.get("full_stride", {}))
    if isinstance(problem.get("half_stride"), dict):
        distance = column["x"][-1] - column["x"][0]
        t = np.concatenate([t, t[1:] + (t[-1] - t[0])])
        mirrored = {"x": column["x"][1:] + distance, "y": column["y"][1:],
                    "phi": column["phi"][1:]}
        for leg in LEGS:
            for name in ("alpha_", "l_"):
                mirrored[name + leg] = column[name + PARTNER[leg]][1:]
        column = {name: np.concatenate([column[name], mirrored[name]])
                  for name in column}
        vertical = {leg: np.concatenate([vertical[leg],
                                         vertical[PARTNER[leg]]])
                    for leg in LEGS}
    speed = stride.get("speed") if isinstance(stride, dict) else None
    gait = root.get("gait", {})
    metrics = root.get("metrics", {})
    return {
        "t": t, "q": column, "vertical": vertical, "l1": l1,
        "r_foot": r_foot, "speed": speed if is_number(speed) else math.nan,
        "label": gait.get("label", "?") if isinstance(gait, dict) else "?",
        "cot": (metrics.get("cost_of_transport")
                if isinstance(metrics, dict) else None),
        "scheme": root.get("scheme", "?"),
        "knots": root.get("knots", len(t)),
        "usable": root.get("usable") is True,
    }


def hip_position(gait, k, leg):
    q = gait["q"]
    s = HIP_SIDE[leg] * gait["l1"]
    return (q["x"][k] + s * math.cos(q["phi"][k]),
            q["y"][k] + s * math.sin(q["phi"][k]))


def foot_position(gait, k, leg):
    """The centre of the foot of `leg` at knot k."""
    q = gait["q"]
    hip = hip_position(gait, k, leg)
    theta = q["phi"][k] + q["alpha_" + leg][k]
    length = q["l_" + leg][k]
    return (hip[0] + length * math.sin(theta),
            hip[1] - length * math.cos(theta))


def loaded(gait, k, leg):
    """Whether the foot of `leg` carries a normal force on the interval
    ending at knot k (knot 0: the first interval)."""
    return gait["vertical"][leg][max(k - 1, 0)] > CONTACT_THRESHOLD


def draw_posture(axis, gait, k):
    """The stick figure at knot k; returns the artists drawn."""
    hind = hip_position(gait, k, "HL")
    front = hip_position(gait, k, "FL")
    artists = axis.plot([hind[0], front[0]], [hind[1], front[1]], color="k",
                        linewidth=2.0)
    for leg in LEGS:
        hip = hip_position(gait, k, leg)
        foot = foot_position(gait, k, leg)
        on = loaded(gait, k, leg)
        artists += axis.plot([hip[0], foot[0]], [hip[1], foot[1]],
                             color=COLOURS[leg], linestyle=STYLES[leg],
                             linewidth=2.5 if on else 1.0,
                             alpha=0.9 if on else 0.6)
        circle = plt.Circle(foot, gait["r_foot"], fill=False,
                            color=COLOURS[leg], linewidth=0.8)
        axis.add_patch(circle)
        artists.append(circle)
    return artists


def height_limit(gait):
    return max(1.6, float(np.nanmax(gait["q"]["y"])) + 0.4)


def draw_stick_figures(axis, gait, frames=8):
    n = len(gait["t"])
    axis.axhline(0.0, color="0.3", linewidth=1.0)
    for k in np.unique(np.linspace(0, n - 1, frames).round().astype(int)):
        draw_posture(axis, gait, k)
    axis.set_aspect("equal")
    axis.set_ylim(-0.1, height_limit(gait))
    axis.set_xlabel("x [l0]")
    axis.set_ylabel("y [l0]")
    axis.set_title(title(gait), fontsize=9)


def stance_intervals(force, period):
    """The (start, length) fractions of the stride where `force` exceeds
    the contact threshold, for broken_barh."""
    on = force > CONTACT_THRESHOLD
    n = len(on)
    bars, j = [], 0
    while j < n:
        if on[j]:
            start = j
            while j < n and on[j]:
                j += 1
            bars.append((start / n * period, (j - start) / n * period))
        else:
            j += 1
    return bars


def draw_footfalls(axis, gait):
    for row, leg in enumerate(reversed(LEGS)):
        axis.broken_barh(stance_intervals(gait["vertical"][leg], 1.0),
                         (row - 0.35, 0.7), color=COLOURS[leg],
                         alpha=0.85 if STYLES[leg] == "-" else 0.55)
    axis.set_yticks(range(len(LEGS)))
    axis.set_yticklabels(list(reversed(LEGS)))
    axis.set_xlim(0.0, 1.0)
    axis.set_xlabel("fraction of the stride")
    axis.set_title(title(gait), fontsize=9)


def plot_gaits(out_dir, directories):
    gaits = [read_gait(d) for d in directories]
    figure, axes = plt.subplots(len(gaits), 1, figsize=(8, 2.8 * len(gaits)),
                                squeeze=False)
    for axis, gait in zip(axes[:, 0], gaits):
        draw_stick_figures(axis, gait)
    figure.tight_layout()
    written = save(figure, out_dir, "quadruped_stick_figures")
    figure, axes = plt.subplots(len(gaits), 1, figsize=(7, 1.8 * len(gaits)),
                                squeeze=False)
    for axis, gait in zip(axes[:, 0], gaits):
        draw_footfalls(axis, gait)
    figure.tight_layout()
    written += save(figure, out_dir, "quadruped_footfalls")
    return written


def animate_gait(path, directory):
    """Writes the full stride of the result in `directory` as a looping GIF
    at `path`; returns [path]."""
    gait = read_gait(directory)
    q, t = gait["q"], gait["t"]
    figure, axis = plt.subplots(figsize=(7.2, 3.0))
    reach = gait["l1"] + 1.2
    axis.set_xlim(float(np.nanmin(q["x"])) - reach,
                  float(np.nanmax(q["x"])) + reach)
    axis.set_ylim(-0.1, height_limit(gait))
    axis.set_aspect("equal")
    axis.axhline(0.0, color="0.3", linewidth=1.0)
    axis.set_xlabel("x [l0]")
    axis.set_title(title(gait), fontsize=9)
    return write_animation(path, figure, t,
                           lambda k: draw_posture(axis, gait, k))


def main(argv):
    parser = ArgumentParser(
        prog="plot_quadruped.py",
        description="Stick figures, footfall diagrams and animations of "
                    "quadruped gaits.")
    commands = parser.add_subparsers(dest="command", required=True)
    gait = commands.add_parser("gait", help="stick figures and footfalls")
    gait.add_argument("out_dir")
    gait.add_argument("result_dirs", nargs="+")
    animate = commands.add_parser("animate", help="a looping GIF of a gait")
    animate.add_argument("out_file")
    animate.add_argument("result_dir")
    args = parser.parse_args(argv)
    if args.command == "animate":
        return run_reporting_errors(
            "plot_quadruped.py",
            lambda: animate_gait(args.out_file, args.result_dir))
    return run_reporting_errors(
        "plot_quadruped.py",
        lambda: plot_gaits(args.out_dir, args.result_dirs))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
