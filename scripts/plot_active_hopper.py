#!/usr/bin/env python3
"""Plot active-hopper results as the paper's Figs. 4 and 5 (section III-B).

Two subcommands:

  plot_active_hopper.py trajectories OUT_BASE RESULT_DIR [RESULT_DIR ...]

      Fig. 4. Each RESULT_DIR holds the result.json of one `ceres_gait solve`
      (typically hopper_hop and hopper_stand, each with both schemes):

        problem.name, scheme, knots, h, usable, metrics.positive_work,
        model.coordinates (y, l, u_l), model.inputs (tau_l),
        model.contact_forces (lambda_y),
        trajectory.t, q, tau, lambda (one row per knot; null = non-finite)

      One column per result directory (in the order given), one row per
      quantity vs t: main-body height y, leg length l, motor position u_l,
      contact force lambda_y, motor torque tau_l and the motor power
      tau_k (u_k - u_{k-1}) / h per interval. Row k of tau and lambda acts on
      (t_{k-1}, t_k] and is drawn as a step over that interval (tau row 0 is
      null and lambda row 0 acts on no interval: both are skipped); so is the
      power. Grey: intervals (t_{k-1}, t_k] whose knot k is in contact
      (lambda_y > 1e-3). Writes OUT_BASE.png and OUT_BASE.svg (a trailing
      .png or .svg on OUT_BASE is dropped; missing parent directories are
      created).

  plot_active_hopper.py sweep SWEEP_DIR

      Fig. 5. Reads SWEEP_DIR/sweep.json

        {"problem", "parameter": "apex_height", "points": [
           {"apex_height", "scheme", "knots", "usable", "positive_work", ...},
           ...]}

      and plots the positive work W against the apex height, one line per
      scheme (per scheme and knot count if the points mix knot counts) through
      its usable points; points that are not usable are drawn as hollow
      markers with their own legend entry. Writes
      SWEEP_DIR/fig5_work_vs_apex_height.png/.svg.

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
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
_dont_write_bytecode = sys.dont_write_bytecode
sys.dont_write_bytecode = True  # no __pycache__ next to the script
try:
    from result_files import (  # noqa: E402
        ArgumentParser, InputError, check_trajectory_lengths, is_number,
        load_json, load_result, require_trajectory_keys,
        run_reporting_errors, trajectory_matrix, trajectory_vector)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode

PROG = "plot_active_hopper.py"
FIG5_NAME = "fig5_work_vs_apex_height"
FORMATS = ("png", "svg")
DPI = 150
CONTACT_THRESHOLD = 1e-3  # lambda_y above which a knot counts as in contact

KNOWN_SCHEMES = (
    ("backward_euler", "Backward Euler"),
    ("partial_trapezoid", "Partial trapezoidal"),
)
SCHEME_COLOURS = {"backward_euler": "tab:red", "partial_trapezoid": "tab:blue"}
SCHEME_MARKERS = {"backward_euler": "s", "partial_trapezoid": "o"}
EXTRA_COLOURS = ("tab:green", "tab:purple", "tab:orange", "tab:brown",
                 "tab:pink", "tab:olive", "tab:cyan", "tab:gray")
EXTRA_MARKERS = ("^", "D", "v", "P", "X", "<", ">", "*")

T_LABEL = r"$t\ [\sqrt{l_0/g}]$"
SWEEP_X_LABEL = "apex height y(t0) [l0]"
SWEEP_Y_LABEL = "positive work W [m0 g l0]"


# ---------------------------------------------------------------------------
# Reading the inputs (the generic helpers are in result_files.py).


def _names(value, default, what):
    if value is None:
        return list(default)
    if (not isinstance(value, list)
            or not all(isinstance(v, str) and v for v in value)):
        raise InputError(f"{what} is not a list of names")
    return value


def motor_coordinate(input_name, coordinates):
    """The motor coordinate an input acts on: tau_X -> u_X."""
    if input_name.startswith("tau_"):
        candidate = "u_" + input_name[len("tau_"):]
        if candidate in coordinates:
            return candidate
    return "u_l" if "u_l" in coordinates else None


def interval_power(t, u, tau):
    """tau_k (u_k - u_{k-1}) / (t_k - t_{k-1}) for k = 1 .. n-1 (NaN where an
    interval has no positive length)."""
    dt = np.diff(t)
    work = tau[1:] * np.diff(u)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(dt > 0, work / np.where(dt > 0, dt, 1.0), math.nan)


def positive_work(u, tau):
    """sum_k max(0, tau_k (u_k - u_{k-1})), NaN-free terms only."""
    work = tau[1:] * np.diff(u)
    work = work[np.isfinite(work)]
    return float(np.sum(np.maximum(work, 0.0)))


def read_result(directory):
    if not os.path.isdir(directory):
        raise InputError(f"result directory not found: {directory}")
    root, where = load_result(directory)
    model = root.get("model", {})
    traj = root.get("trajectory")
    if not isinstance(model, dict):
        raise InputError(f"{where}: model is not an object")
    if not isinstance(traj, dict):
        raise InputError(f"{where}: trajectory is missing or not an object")

    problem = root.get("problem")
    if isinstance(problem, dict):
        problem = problem.get("name")
    if not isinstance(problem, str) or not problem:
        problem = os.path.basename(os.path.normpath(directory))
    scheme = root.get("scheme")
    if not isinstance(scheme, str) or not scheme:
        raise InputError(f"{where}: scheme is not a string")
    usable = root.get("usable", True)
    if not isinstance(usable, bool):
        raise InputError(f"{where}: usable is not a boolean")

    coordinates = _names(model.get("coordinates"), ("y", "l", "u_l"),
                         f"{where}: model.coordinates")
    inputs = _names(model.get("inputs"), ("tau_l",), f"{where}: model.inputs")
    forces = _names(model.get("contact_forces"), ("lambda_y",),
                    f"{where}: model.contact_forces")
    idx = {name: j for j, name in enumerate(coordinates)}
    for name in ("y", "l"):
        if name not in idx:
            raise InputError(f"{where}: model.coordinates lacks {name}")
    if not inputs:
        raise InputError(f"{where}: model.inputs is empty")
    if not forces:
        raise InputError(f"{where}: model.contact_forces is empty")
    input_name = "tau_l" if "tau_l" in inputs else inputs[0]
    motor = motor_coordinate(input_name, coordinates)
    if motor is None:
        raise InputError(f"{where}: no motor coordinate for input "
                         f"{input_name}")
    force_name = "lambda_y" if "lambda_y" in forces else forces[0]

    require_trajectory_keys(traj, ("t", "q", "tau", "lambda"), where)
    t = trajectory_vector(traj, "t", where)
    n = len(t)
    if n < 2:
        raise InputError(f"{where}: trajectory has fewer than 2 knots")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError(f"{where}: trajectory.t is not finite and "
                         f"increasing")
    q = trajectory_matrix(traj, "q", len(coordinates), where)
    tau = trajectory_matrix(traj, "tau", len(inputs), where)
    lam = trajectory_matrix(traj, "lambda", len(forces), where)
    check_trajectory_lengths(n, (q, tau, lam), where)

    u = q[:, idx[motor]]
    tau_l = tau[:, inputs.index(input_name)]
    tau_l[0] = math.nan  # row 0 acts on no interval
    lam_y = lam[:, forces.index(force_name)]

    metrics = root.get("metrics", {})
    work = metrics.get("positive_work") if isinstance(metrics, dict) else None
    work_computed = not is_number(work)
    if work_computed:
        work = positive_work(u, tau_l)
    return {
        "directory": directory,
        "problem": problem,
        "scheme": scheme,
        "usable": usable,
        "knots": n,
        "h": float(root["h"]) if is_number(root.get("h")) else
             float(np.mean(np.diff(t))),
        "positive_work": float(work),
        "work_computed": work_computed,
        "t": t,
        "y": q[:, idx["y"]],
        "l": q[:, idx["l"]],
        "u": u,
        "motor": motor,
        "input": input_name,
        "force": force_name,
        "tau": tau_l,
        "lambda": lam_y,
        "power": interval_power(t, u, tau_l),
    }


def read_sweep(directory):
    if not os.path.isdir(directory):
        raise InputError(f"sweep directory not found: {directory}")
    path = os.path.join(directory, "sweep.json")
    root = load_json(path, "sweep.json")
    where = f"malformed sweep.json {path}"
    if not isinstance(root, dict):
        raise InputError(f"{where}: not an object")
    parameter = root.get("parameter", "apex_height")
    if not isinstance(parameter, str) or not parameter:
        raise InputError(f"{where}: parameter is not a name")
    problem = root.get("problem")
    if isinstance(problem, dict):
        problem = problem.get("name")
    if not isinstance(problem, str):
        problem = None
    points = root.get("points")
    if not isinstance(points, list):
        raise InputError(f"{where}: points is not an array")
    if not points:
        raise InputError(f"{where}: points is empty")
    out = []
    for i, p in enumerate(points):
        at = f"{where}: points[{i}]"
        if not isinstance(p, dict):
            raise InputError(f"{at} is not an object")
        if not isinstance(p.get("scheme"), str) or not p["scheme"]:
            raise InputError(f"{at}.scheme is not a string")
        if not is_number(p.get(parameter)):
            raise InputError(f"{at}.{parameter} is not a number")
        work = p.get("positive_work")
        if work is not None and not (isinstance(work, (int, float))
                                     and not isinstance(work, bool)):
            raise InputError(f"{at}.positive_work is not a number or null")
        usable = p.get("usable", True)
        if not isinstance(usable, bool):
            raise InputError(f"{at}.usable is not a boolean")
        knots = p.get("knots")
        if knots is not None and not (isinstance(knots, int)
                                      and not isinstance(knots, bool)):
            raise InputError(f"{at}.knots is not an integer")
        out.append({
            "scheme": p["scheme"],
            "x": float(p[parameter]),
            "work": float(work) if work is not None else math.nan,
            "usable": usable,
            "knots": knots,
        })
    reference = []
    entries = root.get("reference", [])
    if not isinstance(entries, list):
        raise InputError(f"{where}: reference is not an array")
    for i, r in enumerate(entries):
        at = f"{where}: reference[{i}]"
        if not isinstance(r, dict) or not is_number(r.get(parameter)):
            raise InputError(f"{at} has no number {parameter}")
        work = r.get("positive_work")
        if work is not None and not is_number(work):
            raise InputError(f"{at}.positive_work is not a number or null")
        if not isinstance(r.get("usable"), bool):
            raise InputError(f"{at}.usable is not a boolean")
        if r["usable"] and work is not None:
            reference.append((float(r[parameter]), float(work)))
    return {"problem": problem, "parameter": parameter, "points": out,
            "reference": sorted(reference)}


# ---------------------------------------------------------------------------
# Helpers for the figures.


def scheme_title(scheme):
    return dict(KNOWN_SCHEMES).get(scheme, scheme)


def scheme_order(schemes):
    """Known schemes first (in paper order), then others as first seen."""
    present = []
    for s in schemes:
        if s not in present:
            present.append(s)
    known = [s for s, _ in KNOWN_SCHEMES]
    return [s for s in known if s in present] + \
        [s for s in present if s not in known]


def scheme_style(scheme, order):
    """(colour, marker) of a scheme; unknown schemes cycle through extras."""
    if scheme in SCHEME_COLOURS:
        return SCHEME_COLOURS[scheme], SCHEME_MARKERS[scheme]
    extras = [s for s in order if s not in SCHEME_COLOURS]
    i = extras.index(scheme) if scheme in extras else 0
    return (EXTRA_COLOURS[i % len(EXTRA_COLOURS)],
            EXTRA_MARKERS[i % len(EXTRA_MARKERS)])


def contact_intervals(t, lam):
    """Merged [t_{k-1}, t_k] intervals of the knots k >= 1 in contact."""
    intervals = []
    for k in range(1, len(t)):
        if np.isfinite(lam[k]) and lam[k] > CONTACT_THRESHOLD:
            if intervals and intervals[-1][1] == t[k - 1]:
                intervals[-1][1] = t[k]
            else:
                intervals.append([t[k - 1], t[k]])
    return intervals


def shade(ax, intervals):
    for a, b in intervals:
        ax.axvspan(a, b, color="0.9", zorder=0, lw=0)


def steps(ax, t, values, **style):
    """values[1:] held over (t_{k-1}, t_k]: a step line from t_0 to t_n."""
    ax.plot(t, np.concatenate([values[1:2], values[1:]]),
            drawstyle="steps-pre", **style)


def marker_size(num_knots):
    if num_knots <= 80:
        return 3.5
    if num_knots <= 200:
        return 2.2
    return 1.2


def save(fig, base):
    written = []
    for fmt in FORMATS:
        path = f"{base}.{fmt}"
        tmp = f"{path}.tmp"
        metadata = {"Date": None} if fmt == "svg" else None
        fig.savefig(tmp, format=fmt, dpi=DPI, metadata=metadata)
        os.replace(tmp, path)
        written.append(path)
    plt.close(fig)
    return written


def output_base(out_base):
    base = out_base
    for ext in FORMATS:
        if base.lower().endswith("." + ext):
            base = base[:-len(ext) - 1]
            break
    if not base or os.path.basename(base) == "" or os.path.isdir(base):
        raise InputError(f"OUT_BASE is not a file name: {out_base!r}")
    return base


# ---------------------------------------------------------------------------
# Fig. 4: trajectories.


FIG4_ROWS = (
    ("y", r"main body height $y\ [l_0]$"),
    ("l", r"leg length $l\ [l_0]$"),
    ("u", r"motor position $u_l\ [l_0]$"),
    ("lambda", r"contact force $\lambda_y\ [m_0 g]$"),
    ("tau", r"motor torque $\tau_l\ [m_0 g]$"),
    ("power", r"motor power $\tau_l \Delta u_l / h\ [m_0 g \sqrt{g l_0}]$"),
)


def column_title(result):
    title = (f"{result['problem']}, {scheme_title(result['scheme'])}\n"
             f"W = {result['positive_work']:.4g}")
    if result["work_computed"]:
        title += " (from trajectory)"
    title += f"  (N = {result['knots']}, h = {result['h']:.4g})"
    if not result["usable"]:
        title += "\nnot usable"
    return title


def plot_fig4(results, base):
    ncols = len(results)
    nrows = len(FIG4_ROWS)
    fig, axes = plt.subplots(nrows, ncols,
                             figsize=(4.6 * ncols + 1.2, 2.3 * nrows + 1.3),
                             sharex="col", sharey="row", squeeze=False)
    for col, r in enumerate(results):
        colour = SCHEME_COLOURS.get(r["scheme"], "tab:green")
        ls = "-" if r["usable"] else "--"
        ms = marker_size(r["knots"])
        contact = contact_intervals(r["t"], r["lambda"])
        for row, (key, ylabel) in enumerate(FIG4_ROWS):
            ax = axes[row][col]
            shade(ax, contact)
            if key in ("lambda", "tau", "power"):
                ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
            if key in ("y", "l", "u"):
                ax.plot(r["t"], r[key], color=colour, lw=1.3, ls=ls,
                        marker="o", ms=ms, zorder=3)
            elif key == "power":
                power = np.concatenate([[math.nan], r["power"]])
                steps(ax, r["t"], power, color=colour, lw=1.3, ls=ls,
                      zorder=3)
                # Positive work, the cost W, filled.
                pos = np.maximum(np.nan_to_num(r["power"]), 0.0)
                ax.fill_between(r["t"], np.concatenate([pos[:1], pos]),
                                step="pre", color=colour, alpha=0.25, lw=0,
                                zorder=2)
            else:
                steps(ax, r["t"], r[key], color=colour, lw=1.3, ls=ls,
                      zorder=3)
                ax.plot(r["t"][1:], r[key][1:], ls="none", marker="o",
                        ms=ms * 0.8, color=colour, zorder=4)
            ax.grid(True, lw=0.4, alpha=0.5)
            if col == 0:
                ax.set_ylabel(ylabel, fontsize=9.5)
            if row == 0:
                ax.set_title(column_title(r), fontsize=10)
            if row == nrows - 1:
                ax.set_xlabel(T_LABEL)
        axes[0][col].set_xlim(r["t"][0], r["t"][-1])
    # One line over three columns or more, three over fewer.
    fig.suptitle((" " if ncols >= 3 else "\n").join((
        "Active 1D hopper: optimal trajectories",
        r"(grey: contact, $\lambda_y > 10^{-3}$; $\lambda$, $\tau$ and "
        "power are held",
        "over (t$_{k-1}$, t$_k$]; filled: positive motor power)")),
        fontsize=11)
    fig.tight_layout()
    return save(fig, base)


# ---------------------------------------------------------------------------
# Fig. 5: positive work vs apex height.


def plot_fig5(sweep, directory):
    points = sweep["points"]
    order = scheme_order(p["scheme"] for p in points)
    knot_counts = sorted({p["knots"] for p in points
                          if p["knots"] is not None})
    by_knots = len({p["knots"] for p in points}) > 1
    groups = []
    for scheme in order:
        ks = sorted({p["knots"] for p in points if p["scheme"] == scheme},
                    key=lambda k: (k is None, k or 0))
        for k in ks if by_knots else [None]:
            members = [p for p in points if p["scheme"] == scheme
                       and (not by_knots or p["knots"] == k)]
            groups.append((scheme, k, sorted(members, key=lambda p: p["x"])))

    fig, ax = plt.subplots(figsize=(8.5, 5.8))
    handles, labels = [], []
    missing = []
    linestyles = ("-", "--", ":", "-.")
    for g, (scheme, knots, members) in enumerate(groups):
        colour, marker = scheme_style(scheme, order)
        ls = linestyles[[k for s, k, _ in groups if s == scheme].index(knots)
                        % len(linestyles)] if by_knots else "-"
        name = scheme_title(scheme)
        if by_knots and knots is not None:
            name += f", N = {knots}"
        good = [p for p in members if p["usable"] and math.isfinite(p["work"])]
        bad = [p for p in members
               if not p["usable"] and math.isfinite(p["work"])]
        missing += [p for p in members if not math.isfinite(p["work"])]
        # The line runs through the usable points only.
        line, = ax.plot([p["x"] for p in good], [p["work"] for p in good],
                        color=colour, marker=marker, ms=6.5, lw=1.6, ls=ls,
                        zorder=3)
        handles.append(Line2D([], [], color=colour, marker=marker, ms=6.5,
                              lw=1.6, ls=ls))
        labels.append(name)
        if bad:
            ax.plot([p["x"] for p in bad], [p["work"] for p in bad],
                    ls="none", marker=marker, ms=7.5, mfc="none",
                    mec=colour, mew=1.5, zorder=4)
            handles.append(Line2D([], [], ls="none", marker=marker, ms=7.5,
                                  mfc="none", mec=colour, mew=1.5))
            labels.append(f"{name} (not usable)")
    if sweep["reference"]:
        # The multiple-shooting reference (usable heights only).
        ax.plot([x for x, _ in sweep["reference"]],
                [w for _, w in sweep["reference"]],
                color="black", marker="s", ms=5.5, lw=1.6, ls="--", zorder=5)
        handles.append(Line2D([], [], color="black", marker="s", ms=5.5,
                              lw=1.6, ls="--"))
        labels.append("multiple shooting (reference)")
    ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
    if sweep["parameter"] == "apex_height":
        ax.set_xlabel(SWEEP_X_LABEL)
    else:
        ax.set_xlabel(sweep["parameter"])
    ax.set_ylabel(SWEEP_Y_LABEL)
    title = "Positive actuator work vs apex height"
    if sweep["problem"]:
        title = f"{sweep['problem']}: positive actuator work vs apex height"
    if len(knot_counts) == 1:
        title += f" ({knot_counts[0]} knots)"
    ax.set_title(title, fontsize=12)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(handles, labels, loc="best", fontsize=9.5, framealpha=0.9)
    if missing:
        text = "no W (not plotted): " + ", ".join(
            f"{scheme_title(p['scheme'])} at {p['x']:g}" for p in missing[:6])
        if len(missing) > 6:
            text += f", ... ({len(missing)} in all)"
        ax.text(0.01, 0.01, text, transform=ax.transAxes, fontsize=8,
                color="0.35", ha="left", va="bottom")
    fig.tight_layout()
    return save(fig, os.path.join(directory, FIG5_NAME))


# ---------------------------------------------------------------------------


def main(argv=None):
    parser = ArgumentParser(
        prog=PROG,
        description="Plot active-hopper results as the paper's Fig. 4 "
                    "(trajectories of hopper_hop / hopper_stand) and Fig. 5 "
                    "(positive work vs apex height of a sweep), as PNG and "
                    "SVG files.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    traj = sub.add_parser(
        "trajectories",
        help="Fig. 4: y, l, u_l, lambda_y, tau_l and motor power vs t, one "
             "column per result directory",
        description="Fig. 4: y, l, u_l, lambda_y, tau_l and motor power vs "
                    "t, one column per result directory; writes "
                    "OUT_BASE.png and OUT_BASE.svg.")
    traj.add_argument("out_base", metavar="OUT_BASE",
                      help="output path without extension")
    traj.add_argument("result_dirs", metavar="RESULT_DIR", nargs="+",
                      help="directory holding a result.json")
    sweep = sub.add_parser(
        "sweep",
        help="Fig. 5: positive work vs apex height from SWEEP_DIR/sweep.json",
        description="Fig. 5: positive work W vs apex height, one line per "
                    "scheme; writes SWEEP_DIR/" + FIG5_NAME + ".png/.svg.")
    sweep.add_argument("sweep_dir", metavar="SWEEP_DIR",
                       help="directory holding sweep.json")
    args = parser.parse_args(argv)

    def make_figures():
        if args.command == "trajectories":
            base = output_base(args.out_base)
            results = [read_result(d) for d in args.result_dirs]
            parent = os.path.dirname(base)
            if parent:
                os.makedirs(parent, exist_ok=True)
            return plot_fig4(results, base)
        return plot_fig5(read_sweep(args.sweep_dir), args.sweep_dir)

    return run_reporting_errors(PROG, make_figures)


if __name__ == "__main__":
    sys.exit(main())
