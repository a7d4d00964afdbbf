#!/usr/bin/env python3
"""Plot a biped speed sweep (`ceres_gait sweep biped`) as the paper's
Figs. 6-9, with an animation of each gait shown.

  plot_sweep.py SWEEP_DIR [--out_dir=DIR] [--with=OTHER_SWEEP_DIR ...]

Reads SWEEP_DIR/sweep.json (ceres_gait/studies/speed_sweep_file.h): per point scheme,
speed, usable, cost_of_transport, stride_time, gait.label,
gait.double_support_time, gait.flight_time and directory (the winning
result directory, relative to SWEEP_DIR). Writes under DIR (default
SWEEP_DIR):

  fig8_cost_of_transport.png/.svg   COT against speed, one panel per scheme,
      each point coloured by its gait label, points that are not usable
      drawn hollow; in a refined sweep (ceres_gait/studies/speed_sweep_reference.h)
      the multiple-shooting COT of the prescribed walking and running
      sequences as dashed lines in every panel (usable references only);
      with --with (repeatable), each other sweep's usable points of the
      same scheme as smaller hollow markers of another shape, labelled by
      its grid ("N = 100"), and its references as dotted lines: e.g. the
      same speeds at two grids in one figure;
  fig9_support_and_flight.png/.svg  double-support time and flight time of
      the full stride against speed, per scheme;
  <scheme>/fig6_stick_figures.png/.svg, <scheme>/fig7_vertical_forces...
      Figs. 6 and 7 (scripts/plot_biped.py) at three speeds: the middle
      usable speed of each gait label in the order the labels first appear
      with speed, then, if fewer than three labels, the lowest, highest and
      middle usable speeds;
  <scheme>/animation_v<speed>_<label>.gif  the full stride of each of those
      speeds, for the last scheme of the sweep (plot_biped.py animate).
A quadruped sweep gets, in place of Figs. 6-7, <scheme>/quadruped_stick_figures
and <scheme>/quadruped_footfalls (scripts/plot_quadruped.py) at the same
three speeds, and the same animations; a sweep of another model gets Figs.
8-9 and a note on stderr.

Exit status: 0 on success (the written paths are printed, one per line), 2
with a one-line message on stderr when the input is missing or malformed, 1
when the figures cannot be written.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
_dont_write_bytecode = sys.dont_write_bytecode
sys.dont_write_bytecode = True
try:
    import plot_biped  # noqa: E402
    import plot_quadruped  # noqa: E402
    from result_files import (  # noqa: E402
        ArgumentParser, InputError, is_number, load_json, load_result,
        run_reporting_errors)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode

GAIT_COLOURS = {
    "walking": "tab:blue",
    "elastic_walking": "tab:green",
    "running": "tab:red",
    "swap_walking": "tab:cyan",  # a reference sequence only (L, R)
    "skipping": "tab:brown",
    "hopping": "tab:purple",
    "standing": "tab:gray",
    "other": "tab:orange",
    # the quadruped's (ceres_gait/analysis/quadruped_gait_label.h)
    "walk": "tab:blue",
    "trot": "tab:red",
    "pace": "tab:pink",
    "bound": "tab:olive",
    "half_bound": "tab:green",
    "transverse_gallop": "tab:brown",
    "rotary_gallop": "tab:cyan",
    "pronk": "tab:purple",
}
# The gait figures of each model: Figs. 6-7 for the biped, stick figures and
# footfall diagrams for the quadruped.
GAIT_SCRIPTS = {"planar_biped": plot_biped, "planar_quadruped": plot_quadruped}
SCHEME_NAMES = {"backward_euler": "backward Euler",
                "partial_trapezoid": "partial trapezoidal"}


def read_sweep(sweep_dir):
    """The points of sweep.json grouped by scheme (in file order), each
    sorted by speed: {scheme: [point dict]}."""
    path = os.path.join(sweep_dir, "sweep.json")
    root = load_json(path, "sweep file")
    if not isinstance(root, dict) or root.get("parameter") != "speed":
        raise InputError(f"{path}: not a speed sweep (parameter != speed)")
    points = root.get("points")
    if not isinstance(points, list) or not points:
        raise InputError(f"{path}: points is missing or empty")
    schemes = {}
    for i, point in enumerate(points):
        where = f"{path}: points[{i}]"
        if not isinstance(point, dict):
            raise InputError(f"{where}: not an object")
        gait = point.get("gait")
        if not isinstance(gait, dict):
            raise InputError(f"{where}.gait is missing")
        for key in ("speed", "stride_time"):
            if not is_number(point.get(key)):
                raise InputError(f"{where}.{key} must be a number")
        for key in ("double_support_time", "flight_time"):
            if not is_number(gait.get(key)):
                raise InputError(f"{where}.gait.{key} must be a number")
        for key in ("scheme", "directory"):
            if not isinstance(point.get(key), str):
                raise InputError(f"{where}.{key} must be a string")
        cot = point.get("cost_of_transport")
        schemes.setdefault(point["scheme"], []).append({
            "speed": float(point["speed"]),
            "knots": point["knots"] if isinstance(point.get("knots"), int)
            else None,
            "usable": point.get("usable") is True,
            "cot": float(cot) if is_number(cot) else float("nan"),
            "label": str(gait.get("label", "other")),
            "double_support_time": float(gait["double_support_time"]),
            "flight_time": float(gait["flight_time"]),
            "directory": os.path.join(sweep_dir, point["directory"]),
        })
    for entries in schemes.values():
        entries.sort(key=lambda p: p["speed"])
    return schemes


def read_references(sweep_dir):
    """The usable shooting references of sweep.json by gait, each sorted by
    speed: {gait: [(speed, cot)]}; empty when the sweep was not refined."""
    path = os.path.join(sweep_dir, "sweep.json")
    root = load_json(path, "sweep file")
    references = root.get("reference", [])
    if not isinstance(references, list):
        raise InputError(f"{path}: reference must be a list")
    gaits = {}
    for i, reference in enumerate(references):
        where = f"{path}: reference[{i}]"
        if not isinstance(reference, dict):
            raise InputError(f"{where}: not an object")
        if not isinstance(reference.get("gait"), str):
            raise InputError(f"{where}.gait must be a string")
        if not is_number(reference.get("speed")):
            raise InputError(f"{where}.speed must be a number")
        cot = reference.get("cost_of_transport")
        if reference.get("usable") is True and is_number(cot):
            gaits.setdefault(reference["gait"], []).append(
                (float(reference["speed"]), float(cot)))
    for entries in gaits.values():
        entries.sort()
    return gaits


def colour(label):
    return GAIT_COLOURS.get(label, "tab:orange")


def per_scheme_figure(out_dir, schemes, base, ylabel, draw):
    """One panel per scheme against speed, draw(axis, scheme, points)
    filling each; saved as out_dir/base.png/.svg."""
    figure, axes = plt.subplots(1, len(schemes), sharey=True, squeeze=False,
                                figsize=(5.0 * len(schemes), 3.6))
    for axis, (scheme, points) in zip(axes[0], schemes.items()):
        draw(axis, scheme, points)
        axis.set_xlabel("speed [sqrt(l0 g)]")
        axis.set_title(SCHEME_NAMES.get(scheme, scheme), fontsize=10)
        axis.legend(fontsize=8)
        axis.grid(alpha=0.3)
    axes[0][0].set_ylabel(ylabel)
    figure.tight_layout()
    return plot_biped.save(figure, out_dir, base)


# The markers of the --with sweeps, in turn.
OTHER_MARKERS = ("s", "^", "D", "v")


def grid_name(points):
    """"N = <knots>" of a sweep's points (knots as the sweep file has them;
    several: "N = 40/100"), or "" without knots."""
    knots = sorted({p["knots"] for p in points if p.get("knots")})
    return "N = " + "/".join(str(k) for k in knots) if knots else ""


def draw_other_sweep(axis, points, references, marker):
    """Another sweep's usable points (hollow, `marker`) and references
    (dotted) in a Fig. 8 panel."""
    usable = [p for p in points if p["usable"]]
    name = grid_name(points) or "other sweep"
    axis.plot([p["speed"] for p in usable], [p["cot"] for p in usable],
              color="0.75", linewidth=0.6, linestyle=":", zorder=1)
    for i, p in enumerate(usable):
        axis.scatter(p["speed"], p["cot"], s=22, marker=marker, zorder=2,
                     color="none", edgecolors=colour(p["label"]),
                     label=name if i == 0 else None)
    for gait, entries in (references or {}).items():
        axis.plot([speed for speed, _ in entries],
                  [cot for _, cot in entries], ":", color=colour(gait),
                  linewidth=1.0, zorder=1,
                  label=f"shooting, {gait} ({name} sweep)")


def draw_cost_of_transport(axis, points, references=None, others=()):
    """Fig. 8 of one scheme: the points by gait, the references (dashed),
    and each of `others` ((points, references) of another sweep)."""
    axis.plot([p["speed"] for p in points], [p["cot"] for p in points],
              color="0.6", linewidth=0.8, zorder=1)
    if others and grid_name(points):
        axis.plot([], [], color="0.6", marker="o",
                  label=f"{grid_name(points)} (filled)")
    for k, (other_points, other_references) in enumerate(others):
        draw_other_sweep(axis, other_points, other_references,
                         OTHER_MARKERS[k % len(OTHER_MARKERS)])
    for gait, entries in (references or {}).items():
        axis.plot([speed for speed, _ in entries],
                  [cot for _, cot in entries], "--", marker="x",
                  color=colour(gait), linewidth=1.0, zorder=1,
                  label=f"shooting, {gait} sequence")
    seen = set()
    for p in points:
        first = p["label"] not in seen
        seen.add(p["label"])
        axis.scatter(p["speed"], p["cot"], s=28, zorder=2,
                     color=colour(p["label"]) if p["usable"] else "none",
                     edgecolors=colour(p["label"]),
                     label=p["label"] if first else None)


def draw_support_and_flight(axis, points):
    usable = [p for p in points if p["usable"]]
    speeds = [p["speed"] for p in usable]
    axis.plot(speeds, [p["double_support_time"] for p in usable], "o-",
              color="tab:blue", label="double support")
    axis.plot(speeds, [p["flight_time"] for p in usable], "s-",
              color="tab:red", label="flight")


def representative_points(points, count=3):
    """Up to `count` usable points: the middle one of each gait label, in
    the order the labels first appear with speed, then the lowest, highest
    and middle usable speeds not chosen yet; sorted by speed."""
    usable = [p for p in points if p["usable"]]
    chosen = []
    labels = []
    for p in usable:
        if p["label"] not in labels:
            labels.append(p["label"])
    for label in labels:
        same = [p for p in usable if p["label"] == label]
        chosen.append(same[len(same) // 2])
    chosen = chosen[:count]
    for p in (usable[:1] + usable[-1:] + usable[len(usable) // 2:][:1]):
        if len(chosen) < count and p not in chosen:
            chosen.append(p)
    return sorted(chosen, key=lambda p: p["speed"])


def plot_speed_figures(sweep_dir, out_dir, schemes, other_dirs=()):
    """Figs. 8 and 9 of the points `schemes` (read_sweep) into out_dir, with
    the sweeps of other_dirs in Fig. 8; returns the paths written."""
    references = read_references(sweep_dir)
    others = [(read_sweep(d), read_references(d)) for d in other_dirs]

    def fig8(axis, scheme, points):
        draw_cost_of_transport(
            axis, points, references,
            [(o.get(scheme, []), r) for o, r in others])
    written = per_scheme_figure(
        out_dir, schemes, "fig8_cost_of_transport", "cost of transport", fig8)
    written += per_scheme_figure(
        out_dir, schemes, "fig9_support_and_flight",
        "time per stride [sqrt(l0/g)]",
        lambda axis, scheme, points: draw_support_and_flight(axis, points))
    return written


def model_name(directory):
    """The model name of the result in `directory`."""
    root, where = load_result(directory)
    model = root.get("model")
    if not isinstance(model, dict) or not isinstance(model.get("name"), str):
        raise InputError(f"{where}: model.name missing")
    return model["name"]


def plot_sweep(sweep_dir, out_dir, other_dirs=()):
    out_dir = out_dir or sweep_dir
    schemes = read_sweep(sweep_dir)
    written = plot_speed_figures(sweep_dir, out_dir, schemes, other_dirs)
    last = list(schemes)[-1]
    for scheme, points in schemes.items():
        shown = representative_points(points)
        if not shown:
            continue
        model = model_name(shown[0]["directory"])
        if model not in GAIT_SCRIPTS:
            print(f"plot_sweep.py: stick figures and animations are drawn "
                  f"for the planar biped and quadruped; a {model} sweep "
                  f"gets Figs. 8-9 only", file=sys.stderr)
            break
        gait_script = GAIT_SCRIPTS[model]
        scheme_dir = os.path.join(out_dir, scheme)
        written += gait_script.plot_gaits(scheme_dir,
                                          [p["directory"] for p in shown])
        if scheme != last:
            continue
        for p in shown:
            name = f"animation_v{p['speed']:g}_{p['label']}.gif"
            written += gait_script.animate_gait(
                os.path.join(scheme_dir, name), p["directory"])
    return written


def main(argv):
    parser = ArgumentParser(
        prog="plot_sweep.py",
        description="Figs. 6-9 and gait animations of a biped speed sweep.")
    parser.add_argument("sweep_dir")
    parser.add_argument("--out_dir", default=None)
    parser.add_argument("--with", dest="other_dirs", action="append",
                        default=[], metavar="OTHER_SWEEP_DIR",
                        help="another sweep drawn in Fig. 8 (repeatable)")
    args = parser.parse_args(argv)
    return run_reporting_errors(
        "plot_sweep.py",
        lambda: plot_sweep(args.sweep_dir, args.out_dir, args.other_dirs))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
