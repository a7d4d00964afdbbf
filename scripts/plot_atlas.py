#!/usr/bin/env python3
"""Plot a gait atlas (`ceres_gait atlas biped`): the optimal gait and its cost
of transport over speed x a model parameter.

  plot_atlas.py ATLAS_DIR [--out_dir=DIR]

Reads ATLAS_DIR/atlas.json (ceres_gait/studies/gait_atlas_file.h): parameter,
problem_value, points [{value, scheme, speed, usable, label,
cost_of_transport}] and transitions [{value, scheme, from, to, speed}].
Writes under DIR (default ATLAS_DIR):

  atlas_gaits.png/.svg  one panel per scheme: speed on x, the parameter on
      y, each point a cell coloured by its winning gait (blank where it is
      not usable); the transition lines, one per pair of gaits (from -> to),
      through each value's transition speed (the midpoint between the two
      speeds it lies between), named in the legend; a dotted white line at
      the problem's own value;
  atlas_cot.png/.svg    the same cells coloured by log10 of the COT, with
      the same transition lines.

Exit status: 0 on success (the written paths are printed, one per line), 2
with a one-line message on stderr when the input is missing or malformed, 1
when the figures cannot be written.
"""

import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
_dont_write_bytecode = sys.dont_write_bytecode
sys.dont_write_bytecode = True
try:
    from plot_sweep import GAIT_COLOURS, SCHEME_NAMES  # noqa: E402
    from result_files import (  # noqa: E402
        ArgumentParser, InputError, is_number, load_json,
        run_reporting_errors)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode


def check_entry(entry, where, numbers, strings):
    """An InputError naming the field unless entry is an object with a
    number at each key of `numbers` and a string at each of `strings`."""
    if not isinstance(entry, dict):
        raise InputError(f"{where}: not an object")
    for key in numbers:
        if not is_number(entry.get(key)):
            raise InputError(f"{where}.{key} must be a number")
    for key in strings:
        if not isinstance(entry.get(key), str):
            raise InputError(f"{where}.{key} must be a string")


def read_atlas(atlas_dir):
    """(parameter, problem_value, {scheme: [point]}, {scheme: [transition]})
    from atlas.json; every point and transition checked field by field."""
    path = os.path.join(atlas_dir, "atlas.json")
    root = load_json(path, "atlas file")
    if not isinstance(root, dict):
        raise InputError(f"{path}: not a JSON object")
    parameter = root.get("parameter")
    if not isinstance(parameter, str) or not parameter:
        raise InputError(f"{path}: parameter must be a string")
    problem_value = root.get("problem_value")
    points = root.get("points")
    if not isinstance(points, list) or not points:
        raise InputError(f"{path}: points is missing or empty")
    schemes = {}
    for i, point in enumerate(points):
        check_entry(point, f"{path}: points[{i}]", ("value", "speed"),
                    ("scheme", "label"))
        cot = point.get("cost_of_transport")
        schemes.setdefault(point["scheme"], []).append({
            "value": float(point["value"]),
            "speed": float(point["speed"]),
            "usable": point.get("usable") is True,
            "label": point["label"],
            "cot": float(cot) if is_number(cot) else math.nan})
    transitions = {}
    entries = root.get("transitions", [])
    if not isinstance(entries, list):
        raise InputError(f"{path}: transitions must be a list")
    for i, entry in enumerate(entries):
        check_entry(entry, f"{path}: transitions[{i}]", ("value", "speed"),
                    ("scheme", "from", "to"))
        transitions.setdefault(entry["scheme"], []).append(entry)
    return (parameter, problem_value if is_number(problem_value) else None,
            schemes, transitions)


def cell_edges(centres):
    """Edges of cells around sorted centres (half-way between neighbours)."""
    centres = np.asarray(centres, dtype=float)
    if centres.size == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    middle = 0.5 * (centres[1:] + centres[:-1])
    return np.concatenate(([2 * centres[0] - middle[0]], middle,
                           [2 * centres[-1] - middle[-1]]))


def grid_of(points):
    """Sorted speeds and values, and the point at each (value, speed)."""
    speeds = sorted({p["speed"] for p in points})
    values = sorted({p["value"] for p in points})
    at = {(p["value"], p["speed"]): p for p in points}
    return speeds, values, at


# The transition lines' styles, one per pair of gaits in turn.
TRANSITION_STYLES = (("-", "o"), ("--", "s"), (":", "^"), ("-.", "D"))


def draw_transitions(axes, transitions):
    """A line per pair of gaits (from -> to) through each value's transition
    speed, named in the panel's legend."""
    pairs = {}
    for entry in transitions:
        pairs.setdefault((entry["from"], entry["to"]), []).append(
            (float(entry["value"]), float(entry["speed"])))
    for k, ((low, high), marks) in enumerate(sorted(pairs.items())):
        marks.sort()
        line, marker = TRANSITION_STYLES[k % len(TRANSITION_STYLES)]
        axes.plot([m[1] for m in marks], [m[0] for m in marks], color="k",
                  linestyle=line, marker=marker, markersize=4,
                  linewidth=1.2, label=f"{low} \u2192 {high}")


def draw_panel(axes, points, transitions, parameter, problem_value, colour):
    """Cells coloured by colour(point) (an RGBA or None), transitions,
    the problem's value; returns the image."""
    speeds, values, at = grid_of(points)
    image = np.ones((len(values), len(speeds), 4))
    for i, value in enumerate(values):
        for j, speed in enumerate(speeds):
            point = at.get((value, speed))
            rgba = colour(point) if point and point["usable"] else None
            if rgba is not None:
                image[i, j] = rgba
    x, y = cell_edges(speeds), cell_edges(values)
    for i in range(len(values)):
        for j in range(len(speeds)):
            axes.fill_between([x[j], x[j + 1]], y[i], y[i + 1],
                              color=image[i, j], linewidth=0)
    draw_transitions(axes, transitions)
    if problem_value is not None:
        axes.axhline(problem_value, color="white", linestyle=(0, (1, 2)),
                     linewidth=1.5, label=f"the problem's {parameter}")
    if axes.get_legend_handles_labels()[0]:
        axes.legend(fontsize=7, loc="lower right", framealpha=0.9,
                    facecolor="0.85")
    axes.set_xlim(x[0], x[-1])
    axes.set_ylim(y[0], y[-1])
    axes.set_xlabel("speed [sqrt(l0 g)]")
    axes.set_ylabel(parameter)


def save(figure, out_dir, stem):
    written = []
    for extension in ("png", "svg"):
        path = os.path.join(out_dir, f"{stem}.{extension}")
        figure.savefig(path, dpi=120)
        written.append(path)
    plt.close(figure)
    return written


def make_figures(atlas_dir, out_dir):
    parameter, problem_value, schemes, transitions = read_atlas(atlas_dir)
    os.makedirs(out_dir, exist_ok=True)
    written = []
    order = sorted(schemes)
    labels = sorted({p["label"] for ps in schemes.values() for p in ps
                     if p["usable"]})

    def gait_colour(point):
        return mcolors.to_rgba(GAIT_COLOURS.get(point["label"], "tab:orange"))

    figure, axes = plt.subplots(1, len(order), figsize=(5.5 * len(order), 4.4),
                                squeeze=False)
    for k, scheme in enumerate(order):
        draw_panel(axes[0][k], schemes[scheme], transitions.get(scheme, []),
                   parameter, problem_value, gait_colour)
        axes[0][k].set_title(f"optimal gait ({SCHEME_NAMES.get(scheme, scheme)})")
    figure.legend(handles=[Patch(color=GAIT_COLOURS.get(l, "tab:orange"),
                                 label=l) for l in labels],
                  loc="upper center", ncol=max(1, len(labels)), fontsize=8)
    figure.tight_layout(rect=(0, 0, 1, 0.92))
    written += save(figure, out_dir, "atlas_gaits")

    cots = [p["cot"] for ps in schemes.values() for p in ps
            if p["usable"] and p["cot"] > 0]
    if not cots:
        raise InputError(f"{atlas_dir}/atlas.json: no usable point with a "
                         "cost of transport")
    norm = mcolors.LogNorm(vmin=min(cots), vmax=max(max(cots), min(cots) * 1.01))
    cmap = plt.get_cmap("viridis")

    def cot_colour(point):
        return cmap(norm(point["cot"])) if point["cot"] > 0 else None

    figure, axes = plt.subplots(1, len(order), figsize=(5.5 * len(order), 4),
                                squeeze=False, constrained_layout=True)
    for k, scheme in enumerate(order):
        draw_panel(axes[0][k], schemes[scheme], transitions.get(scheme, []),
                   parameter, problem_value, cot_colour)
        axes[0][k].set_title(f"COT ({SCHEME_NAMES.get(scheme, scheme)})")
    figure.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap),
                    ax=axes[0].tolist(), label="cost of transport")
    written += save(figure, out_dir, "atlas_cot")
    return written


def main(argv):
    parser = ArgumentParser(prog="plot_atlas.py", description=__doc__.split(
        "\n\n")[0])
    parser.add_argument("atlas_dir")
    parser.add_argument("--out_dir", default=None)
    args = parser.parse_args(argv)
    out_dir = args.out_dir or args.atlas_dir
    return run_reporting_errors(
        "plot_atlas.py", lambda: make_figures(args.atlas_dir, out_dir))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
