#!/usr/bin/env python3
"""Plot planar-biped gaits as the paper's Figs. 6 and 7 (section III-C).

  plot_biped.py gait OUT_DIR RESULT_DIR [RESULT_DIR ...]
  plot_biped.py animate OUT_FILE.gif RESULT_DIR

Each RESULT_DIR holds the result.json of one `ceres_gait solve biped`
(typically three speeds):

  problem.half_stride.speed, scheme, knots, h, usable, gait.label,
  metrics.cost_of_transport, model.coordinates, model.contact_forces,
  model.parameters.r_foot, trajectory.t, q, lambda

A half-stride result is completed into the full stride by its mirror: the
knots 1 .. N-1 again with the legs swapped (alpha_L <-> alpha_R, l_L <-> l_R),
x advanced by x_N - x_1 and t by the half-stride time; the contact forces of
the second half are those of the first with the feet swapped.

Fig. 6 (OUT_DIR/fig6_stick_figures.png/.svg): one row per result, stick
figures of the full stride drawn at their x position: the main body (a dot at
the hip), each leg from the hip to its round foot, left leg blue and right leg
red, a leg drawn thick on the intervals where its foot carries a normal force
above 1e-3 (the contact threshold of ceres_gait/analysis/gait_analysis.h). Fig. 7
(OUT_DIR/fig7_vertical_forces.png/.svg): one panel per result, the vertical
contact forces lambda_yL and lambda_yR of the full stride against time, each
row k drawn as a step over the interval (t_{k-1}, t_k] it acts on.

Animation (animate OUT_FILE.gif RESULT_DIR): the full stride as a looping
GIF, one frame per knot, the stick figure drawn as in Fig. 6 over the ground
and the path of the hip; it plays one normalised time unit sqrt(l0/g) per
second (1 / h frames per second, at most 50).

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
    from result_files import (  # noqa: E402
        ArgumentParser, InputError, check_trajectory_lengths, is_number,
        load_result, require_trajectory_keys, run_reporting_errors,
        trajectory_matrix, trajectory_vector)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode

CONTACT_THRESHOLD = 1e-3
COORDINATES = ("x", "y", "phi", "alpha_L", "l_L", "alpha_R", "l_R")
FORCES = ("lambda_yL", "lambda_yR")
LEG_COLOURS = ("tab:blue", "tab:red")


def read_gait(directory):
    """The full stride of one result: a dict with t, the coordinates of
    COORDINATES (arrays over knots), the vertical forces per foot (arrays
    over intervals, element j acting on (t_j, t_{j+1}]), r_foot and the
    labels."""
    root, where = load_result(directory)
    model = root.get("model")
    if not isinstance(model, dict):
        raise InputError(f"{where}: model is missing")
    coordinates = model.get("coordinates")
    forces = model.get("contact_forces")
    if not isinstance(coordinates, list) or not isinstance(forces, list):
        raise InputError(f"{where}: model.coordinates or "
                         f"model.contact_forces is missing")
    for name in COORDINATES:
        if name not in coordinates:
            raise InputError(f"{where}: model.coordinates has no {name} "
                             f"(not a planar biped)")
    for name in FORCES:
        if name not in forces:
            raise InputError(f"{where}: model.contact_forces has no {name}")
    parameters = model.get("parameters", {})
    r_foot = parameters.get("r_foot") if isinstance(parameters, dict) else None
    if not is_number(r_foot):
        raise InputError(f"{where}: model.parameters.r_foot is missing")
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
    column = {name: q[:, coordinates.index(name)] for name in COORDINATES}
    vertical = [lam[1:, forces.index(name)] for name in FORCES]

    problem = root.get("problem", {})
    half = isinstance(problem, dict) and isinstance(
        problem.get("half_stride"), dict)
    if half:
        distance = column["x"][-1] - column["x"][0]
        period = t[-1] - t[0]
        t = np.concatenate([t, t[1:] + period])
        mirrored = {"x": column["x"][1:] + distance,
                    "y": column["y"][1:], "phi": column["phi"][1:],
                    "alpha_L": column["alpha_R"][1:],
                    "l_L": column["l_R"][1:],
                    "alpha_R": column["alpha_L"][1:],
                    "l_R": column["l_L"][1:]}
        column = {name: np.concatenate([column[name], mirrored[name]])
                  for name in COORDINATES}
        vertical = [np.concatenate([vertical[0], vertical[1]]),
                    np.concatenate([vertical[1], vertical[0]])]
        speed = problem["half_stride"].get("speed")
    else:
        speed = None
    gait = root.get("gait", {})
    metrics = root.get("metrics", {})
    return {
        "t": t, "q": column, "vertical": vertical, "r_foot": float(r_foot),
        "speed": speed if is_number(speed) else math.nan,
        "label": gait.get("label", "?") if isinstance(gait, dict) else "?",
        "cot": (metrics.get("cost_of_transport")
                if isinstance(metrics, dict) else None),
        "scheme": root.get("scheme", "?"),
        "knots": root.get("knots", len(t)),
        "usable": root.get("usable") is True,
    }


def title(gait):
    cot = gait["cot"]
    cot_text = f"COT {cot:.3f}" if is_number(cot) else "COT -"
    usable = "" if gait["usable"] else ", NOT usable"
    return (f"v = {gait['speed']:.2f}: {gait['label']}, {cot_text} "
            f"({gait['scheme']}, N = {gait['knots']}{usable})")


def foot_position(gait, k, side):
    """The centre of the foot of leg `side` ("L" or "R") at knot k."""
    q = gait["q"]
    theta = q["phi"][k] + q["alpha_" + side][k]
    length = q["l_" + side][k]
    return (q["x"][k] + length * math.sin(theta),
            q["y"][k] - length * math.cos(theta))


def leg_loaded(gait, k, leg):
    """Whether foot `leg` (0 left, 1 right) carries a normal force on the
    interval ending at knot k (knot 0: the first interval)."""
    return gait["vertical"][leg][max(k - 1, 0)] > CONTACT_THRESHOLD


def draw_posture(axis, gait, k):
    """The stick figure at knot k: hip dot, legs, round feet; a leg is thick
    while its foot carries a normal force. Returns the artists drawn."""
    q = gait["q"]
    artists = []
    hip = (q["x"][k], q["y"][k])
    for leg, (side, colour) in enumerate(zip(("L", "R"), LEG_COLOURS)):
        foot = foot_position(gait, k, side)
        loaded = leg_loaded(gait, k, leg)
        artists += axis.plot([hip[0], foot[0]], [hip[1], foot[1]],
                             color=colour, linewidth=2.5 if loaded else 1.0,
                             alpha=0.9 if loaded else 0.6)
        circle = plt.Circle(foot, gait["r_foot"], fill=False, color=colour,
                            linewidth=0.8)
        axis.add_patch(circle)
        artists.append(circle)
    artists += axis.plot(*hip, "o", color="k", markersize=4)
    return artists


def draw_stick_figures(axis, gait, frames=12):
    q = gait["q"]
    n = len(gait["t"])
    knots = np.unique(np.linspace(0, n - 1, frames).round().astype(int))
    axis.axhline(0.0, color="0.3", linewidth=1.0)
    for k in knots:
        draw_posture(axis, gait, k)
    axis.set_aspect("equal")
    axis.set_ylim(-0.1, max(1.6, float(np.nanmax(q["y"])) + 0.2))
    axis.set_xlabel("x [l0]")
    axis.set_ylabel("y [l0]")
    axis.set_title(title(gait), fontsize=9)


def draw_forces(axis, gait):
    t = gait["t"]
    for leg, (side, colour) in enumerate(zip(("L", "R"), LEG_COLOURS)):
        force = gait["vertical"][leg]
        axis.stairs(force, t[:len(force) + 1], color=colour,
                    label=f"lambda_y{side}")
    axis.set_xlabel("t [sqrt(l0/g)]")
    axis.set_ylabel("vertical force [m0 g]")
    axis.set_title(title(gait), fontsize=9)
    axis.legend(fontsize=8)


def save(figure, out_dir, base):
    os.makedirs(out_dir, exist_ok=True)
    written = []
    for extension in ("png", "svg"):
        path = os.path.join(out_dir, f"{base}.{extension}")
        figure.savefig(path, dpi=120)
        written.append(path)
    plt.close(figure)
    return written


def write_animation(path, figure, t, draw_frame):
    """Writes the looping GIF at `path` of draw_frame(k) for every knot k of
    the stride but the last, each frame's artists (draw_frame's return)
    removed before the next is drawn, at one normalised time unit
    sqrt(l0/g) per second (1 / h frames per second, at most 50); closes
    `figure` and returns [path]."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    drawn = []

    def frame(k):
        for artist in drawn:
            artist.remove()
        drawn.clear()
        drawn.extend(draw_frame(k))
        return drawn

    n = len(t)
    step = float(np.median(np.diff(t))) if n > 1 else 1.0
    fps = max(1, min(50, int(round(1.0 / max(step, 1e-3)))))
    animation = FuncAnimation(figure, frame, frames=range(n - 1),
                              blit=False)
    directory_name = os.path.dirname(path)
    if directory_name:
        os.makedirs(directory_name, exist_ok=True)
    animation.save(path, writer=PillowWriter(fps=fps), dpi=80)
    plt.close(figure)
    return [path]


def plot_gaits(out_dir, directories):
    gaits = [read_gait(d) for d in directories]
    figure, axes = plt.subplots(len(gaits), 1,
                                figsize=(7, 3.0 * len(gaits)), squeeze=False)
    for axis, gait in zip(axes[:, 0], gaits):
        draw_stick_figures(axis, gait)
    figure.tight_layout()
    written = save(figure, out_dir, "fig6_stick_figures")
    figure, axes = plt.subplots(len(gaits), 1,
                                figsize=(7, 2.4 * len(gaits)), squeeze=False)
    for axis, gait in zip(axes[:, 0], gaits):
        draw_forces(axis, gait)
    figure.tight_layout()
    written += save(figure, out_dir, "fig7_vertical_forces")
    return written


def animate_gait(path, directory):
    """Writes the full stride of the result in `directory` as a looping GIF
    at `path`; returns [path]."""
    gait = read_gait(directory)
    q = gait["q"]
    t = gait["t"]
    figure, axis = plt.subplots(figsize=(6.4, 3.2))
    reach = 1.3
    axis.set_xlim(float(np.nanmin(q["x"])) - reach,
                  float(np.nanmax(q["x"])) + reach)
    axis.set_ylim(-0.1, max(1.6, float(np.nanmax(q["y"])) + 0.2))
    axis.set_aspect("equal")
    axis.axhline(0.0, color="0.3", linewidth=1.0)
    axis.plot(q["x"], q["y"], color="0.7", linewidth=0.8)
    axis.set_xlabel("x [l0]")
    axis.set_title(title(gait), fontsize=9)
    clock = axis.text(0.02, 0.92, "", transform=axis.transAxes, fontsize=8)

    def draw_frame(k):
        clock.set_text(f"t = {t[k] - t[0]:.2f}")
        return draw_posture(axis, gait, k)

    return write_animation(path, figure, t, draw_frame)


def main(argv):
    parser = ArgumentParser(
        prog="plot_biped.py",
        description="Figs. 6 and 7: stick figures and vertical contact "
                    "forces of biped gaits.")
    commands = parser.add_subparsers(dest="command", required=True)
    gait = commands.add_parser("gait", help="Figs. 6 and 7")
    gait.add_argument("out_dir")
    gait.add_argument("result_dirs", nargs="+")
    animate = commands.add_parser("animate", help="a looping GIF of a gait")
    animate.add_argument("out_file")
    animate.add_argument("result_dir")
    args = parser.parse_args(argv)
    if args.command == "animate":
        return run_reporting_errors(
            "plot_biped.py", lambda: animate_gait(args.out_file,
                                                  args.result_dir))
    return run_reporting_errors(
        "plot_biped.py", lambda: plot_gaits(args.out_dir, args.result_dirs))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
