#!/usr/bin/env python3
"""Plot a passive-hopper comparison directory as the paper's Figs. 2 and 3.

Reads the directory written by `ceres_gait compare hopper_passive`:

  DIR/comparison.json   {"problem", "duration", "analytic_csv", "runs": [
                           {"scheme", "h", "directory", "usable", ...}, ...]}
  DIR/analytic.csv      t,y,l,yd,ld,foot_gap,foot_velocity,lambda_y,energy,
                        in_contact (fine grid; both sides of an impact share t)
  DIR/<run>/result.json model.coordinates / contact_forces / parameters and
                        trajectory.t, q, qd, lambda, energy (one row per knot)

and writes into DIR

  fig2_passive_trajectories.png/.svg  y, foot gap, foot velocity and contact
      force vs t; one column per scheme, the analytic solution in black and
      one colour per step length h (markers at the knots, dashed when the run
      is not usable).
  fig3_passive_energy.png/.svg  E(t)/E0 of the analytic solution and of each
      scheme at h = 0.1 (or the h closest to it), plus one panel per scheme
      with every h.

The discrete lambda of knot k is the average force over (t_{k-1}, t_k]; it is
drawn as a step over that interval. At an impact knot it carries the impulse
divided by h, so the lambda axis is limited to a multiple of the analytic
stance maximum and off-scale knots are marked at the top edge.

Exit status: 0 on success (the written paths are printed, one per line), 2
with a one-line message on stderr when the input is missing or malformed.
"""

import argparse
import csv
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
sys.dont_write_bytecode = True  # no __pycache__ next to the script
try:
    from result_files import (  # noqa: E402
        InputError, check_trajectory_lengths, is_number, load_json,
        load_result, require_trajectory_keys, run_reporting_errors,
        trajectory_matrix, trajectory_vector)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode

PROG = "plot_passive_hopper.py"
FIG2_NAME = "fig2_passive_trajectories"
FIG3_NAME = "fig3_passive_energy"
FORMATS = ("png", "svg")
REFERENCE_H = 0.1
DPI = 150

# Column order and titles of the paper's schemes; any other scheme found in
# comparison.json gets a further column under its raw name.
KNOWN_SCHEMES = (
    ("backward_euler", "Backward Euler"),
    ("partial_trapezoid", "Partial trapezoidal"),
)
# Fig. 3 colours per scheme (the paper's Fig. 3 compares schemes at one h).
SCHEME_COLOURS = {"backward_euler": "tab:red", "partial_trapezoid": "tab:blue"}

# Hopper1D defaults (ceres_gait/models/hopper1d.h), used where result.json omits a value.
DEFAULT_PARAMETERS = {
    "m_mb": 0.95, "m3": 0.05, "k_l": 10.0, "zeta_l": 0.2, "r_foot": 0.05,
    "m_r": 2.4, "l0": 1.0, "g": 1.0,
}
ANALYTIC_COLUMNS = ("t", "y", "foot_gap", "foot_velocity", "lambda_y",
                    "energy")

T_LABEL = r"$t\ [\sqrt{l_0/g}]$"


# ---------------------------------------------------------------------------
# Reading the inputs (the generic helpers are in result_files.py).


def read_comparison(directory):
    if not os.path.isdir(directory):
        raise InputError(f"comparison directory not found: {directory}")
    path = os.path.join(directory, "comparison.json")
    root = load_json(path, "comparison.json")
    if not isinstance(root, dict):
        raise InputError(f"malformed comparison.json {path}: not an object")
    duration = root.get("duration")
    if duration is not None and not (is_number(duration) and duration > 0):
        raise InputError(f"malformed comparison.json {path}: duration is not "
                         f"a positive number")
    analytic_csv = root.get("analytic_csv", "analytic.csv")
    if not isinstance(analytic_csv, str) or not analytic_csv:
        raise InputError(f"malformed comparison.json {path}: analytic_csv is "
                         f"not a file name")
    runs = root.get("runs")
    if not isinstance(runs, list):
        raise InputError(f"malformed comparison.json {path}: runs is not an "
                         f"array")
    for i, run in enumerate(runs):
        where = f"malformed comparison.json {path}: runs[{i}]"
        if not isinstance(run, dict):
            raise InputError(f"{where} is not an object")
        if not isinstance(run.get("scheme"), str) or not run["scheme"]:
            raise InputError(f"{where}.scheme is not a string")
        if not (is_number(run.get("h")) and run["h"] > 0):
            raise InputError(f"{where}.h is not a positive number")
        if not isinstance(run.get("directory"), str) or not run["directory"]:
            raise InputError(f"{where}.directory is not a string")
        if "usable" in run and not isinstance(run["usable"], bool):
            raise InputError(f"{where}.usable is not a boolean")
    return {
        "problem": root.get("problem"),
        "duration": float(duration) if duration is not None else None,
        "analytic_csv": os.path.join(directory, analytic_csv),
        "runs": runs,
    }


def read_analytic(path):
    if not os.path.isfile(path):
        raise InputError(f"analytic solution not found: {path}")
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"cannot read analytic solution {path}: {e}") from None
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        raise InputError(f"malformed analytic solution {path}: empty file")
    header = [c.strip() for c in rows[0]]
    missing = [c for c in ANALYTIC_COLUMNS if c not in header]
    if missing:
        raise InputError(f"malformed analytic solution {path}: missing "
                         f"column(s) {', '.join(missing)}")
    if len(rows) < 2:
        raise InputError(f"malformed analytic solution {path}: no data rows")
    data = {}
    try:
        values = np.array([[float(c) for c in r] for r in rows[1:]
                           if len(r) == len(header)], dtype=float)
    except ValueError as e:
        raise InputError(f"malformed analytic solution {path}: {e}") from None
    if len(values) != len(rows) - 1:
        raise InputError(f"malformed analytic solution {path}: rows with a "
                         f"wrong number of columns")
    for j, name in enumerate(header):
        data[name] = values[:, j]
    if not np.all(np.isfinite(data["t"])) or np.any(np.diff(data["t"]) < 0):
        raise InputError(f"malformed analytic solution {path}: t is not "
                         f"finite and non-decreasing")
    return data


def _energy_from_states(q, qd, idx, p):
    """Hopper1D kinetic + potential energy, for a result without "energy"."""
    y, l = q[:, idx["y"]], q[:, idx["l"]]
    yd, ld = qd[:, idx["y"]], qd[:, idx["l"]]
    u = q[:, idx["u_l"]] if "u_l" in idx else 0.0
    ud = qd[:, idx["u_l"]] if "u_l" in idx else 0.0
    kinetic = (0.5 * p["m_mb"] * yd ** 2 + 0.5 * p["m3"] * (yd - ld) ** 2
               + 0.5 * p["m_r"] * ud ** 2)
    deflection = p["l0"] + u - l
    potential = (p["m_mb"] * p["g"] * y + p["m3"] * p["g"] * (y - l)
                 + 0.5 * p["k_l"] * deflection ** 2)
    return kinetic + potential


def read_run(directory, entry):
    run_dir = os.path.join(directory, entry["directory"])
    root, where = load_result(run_dir)  # as before
    model = root.get("model", {})
    traj = root.get("trajectory")
    if not isinstance(model, dict) or not isinstance(traj, dict):
        raise InputError(f"{where}: model or trajectory is not an object")

    coordinates = model.get("coordinates", ["y", "l", "u_l"])
    forces = model.get("contact_forces", ["lambda_y"])
    if (not isinstance(coordinates, list) or not isinstance(forces, list)
            or not all(isinstance(c, str) for c in coordinates + forces)):
        raise InputError(f"{where}: model.coordinates or "
                         f"model.contact_forces is not a list of names")
    idx = {name: j for j, name in enumerate(coordinates)}
    if "y" not in idx or "l" not in idx:
        raise InputError(f"{where}: model.coordinates lacks y or l")
    lambda_index = forces.index("lambda_y") if "lambda_y" in forces else 0
    parameters = dict(DEFAULT_PARAMETERS)
    given = model.get("parameters", {})
    if isinstance(given, dict):
        parameters.update({k: float(v) for k, v in given.items()
                           if is_number(v)})

    require_trajectory_keys(traj, ("t", "q", "qd"), where)
    t = trajectory_vector(traj, "t", where)
    n = len(t)
    q = trajectory_matrix(traj, "q", len(coordinates), where)
    qd = trajectory_matrix(traj, "qd", len(coordinates), where)
    check_trajectory_lengths(n, (q, qd), where)
    if forces and traj.get("lambda") is not None:
        lam = trajectory_matrix(traj, "lambda", len(forces), where)
        check_trajectory_lengths(n, (lam,), where)
        lam = lam[:, lambda_index]
    else:
        lam = np.full(n, math.nan)
    if traj.get("energy") is not None:
        energy = trajectory_vector(traj, "energy", where)
        check_trajectory_lengths(n, (energy,), where)
    else:
        energy = _energy_from_states(q, qd, idx, parameters)

    usable = entry.get("usable")
    if not isinstance(usable, bool):
        usable = root.get("usable") if isinstance(root.get("usable"),
                                                  bool) else True
    y, l = q[:, idx["y"]], q[:, idx["l"]]
    yd, ld = qd[:, idx["y"]], qd[:, idx["l"]]
    return {
        "scheme": entry["scheme"],
        "h": float(entry["h"]),
        "usable": usable,
        "t": t,
        "y": y,
        "foot_gap": y - l - parameters["r_foot"],
        "foot_velocity": yd - ld,
        "lambda": lam,
        "energy": energy,
    }


# ---------------------------------------------------------------------------
# Helpers for the figures.


def scheme_order(runs):
    """Known schemes first (in paper order), then others as first seen."""
    present = []
    for run in runs:
        if run["scheme"] not in present:
            present.append(run["scheme"])
    known = [s for s, _ in KNOWN_SCHEMES]
    ordered = [s for s in known if s in present]
    ordered += [s for s in present if s not in known]
    return ordered if ordered else known


def scheme_title(scheme):
    return dict(KNOWN_SCHEMES).get(scheme, scheme)


def format_h(h):
    return f"{h:g}"


def pick_reference_h(hs, reference=REFERENCE_H):
    """The h equal to `reference` if present (to rounding), else the closest
    (the smaller of two equally close); None for no h."""
    hs = sorted(set(hs))
    if not hs:
        return None
    for h in hs:
        if math.isclose(h, reference, rel_tol=1e-9, abs_tol=1e-12):
            return h
    return min(hs, key=lambda h: (round(abs(h - reference), 12), h))


def h_colours(hs):
    hs = sorted(set(hs))
    cmap = plt.get_cmap("tab10" if len(hs) <= 10 else "viridis")
    if len(hs) <= 10:
        return {h: cmap(i) for i, h in enumerate(hs)}
    return {h: cmap(i / (len(hs) - 1)) for i, h in enumerate(hs)}


def marker_size(num_knots):
    if num_knots <= 80:
        return 4.0
    if num_knots <= 200:
        return 2.5
    return 1.5


def run_label(run, with_scheme=False):
    label = f"h = {format_h(run['h'])}"
    if with_scheme:
        label = f"{scheme_title(run['scheme'])}, {label}"
    if not run["usable"]:
        label += " (not usable)"
    return label


def stance_intervals(analytic):
    """[t_begin, t_end] of the analytic stance phases (in_contact == 1)."""
    if "in_contact" not in analytic:
        return []
    t = analytic["t"]
    contact = analytic["in_contact"] > 0.5
    intervals = []
    begin = None
    for k in range(len(t)):
        if contact[k] and begin is None:
            begin = t[k]
        elif not contact[k] and begin is not None:
            intervals.append((begin, t[k]))
            begin = None
    if begin is not None:
        intervals.append((begin, t[-1]))
    return [(a, b) for a, b in intervals if b > a]


def shade_stance(ax, intervals):
    for a, b in intervals:
        ax.axvspan(a, b, color="0.92", zorder=0, lw=0)


def lambda_limits(analytic, runs, factor):
    """(bottom, top) of the lambda axis: 0 .. factor x the analytic stance
    maximum (or of the runs' median positive force without a stance)."""
    lam = analytic["lambda_y"]
    finite = lam[np.isfinite(lam)]
    peak = float(np.max(finite)) if finite.size else 0.0
    basis = "analytic stance max"
    if not peak > 0:
        positive = np.concatenate(
            [r["lambda"][np.isfinite(r["lambda"]) & (r["lambda"] > 0)]
             for r in runs] or [np.zeros(0)])
        peak = float(np.median(positive)) if positive.size else 1.0
        basis = "median discrete force" if positive.size else "unit"
    # No more room than the data need: the limit only bites where the
    # discrete force exceeds it (impact knots).
    data_max = peak
    for r in runs:
        lam = r["lambda"][1:]
        lam = lam[np.isfinite(lam)]
        if lam.size:
            data_max = max(data_max, float(np.max(lam)))
    top = min(factor * peak, 1.08 * data_max)
    return -0.05 * top, top, basis


def save(fig, directory, name):
    written = []
    for fmt in FORMATS:
        path = os.path.join(directory, f"{name}.{fmt}")
        tmp = f"{path}.tmp"
        metadata = {"Date": None} if fmt == "svg" else None
        fig.savefig(tmp, format=fmt, dpi=DPI, metadata=metadata)
        os.replace(tmp, path)
        written.append(path)
    plt.close(fig)
    return written


# ---------------------------------------------------------------------------
# Fig. 2: trajectories.


FIG2_ROWS = (
    ("y", "y", r"main body height $y\ [l_0]$"),
    ("foot_gap", "foot_gap", r"foot gap $\phi\ [l_0]$"),
    ("foot_velocity", "foot_velocity",
     r"foot velocity $\dot\phi\ [\sqrt{g l_0}]$"),
    ("lambda_y", "lambda", r"contact force $\lambda\ [m_0 g]$"),
)


def plot_fig2(analytic, runs, duration, directory, lambda_factor):
    schemes = scheme_order(runs)
    colours = h_colours([r["h"] for r in runs])
    stance = stance_intervals(analytic)
    lam_bottom, lam_top, lam_basis = lambda_limits(analytic, runs,
                                                   lambda_factor)
    ncols = len(schemes)
    fig, axes = plt.subplots(4, ncols, figsize=(6.5 * ncols + 0.5, 12.5),
                             sharex=True, sharey="row", squeeze=False)
    for col, scheme in enumerate(schemes):
        scheme_runs = sorted((r for r in runs if r["scheme"] == scheme),
                             key=lambda r: r["h"], reverse=True)
        for row, (a_key, r_key, ylabel) in enumerate(FIG2_ROWS):
            ax = axes[row][col]
            shade_stance(ax, stance)
            if a_key != "y":
                ax.axhline(0.0, color="0.6", lw=0.6, zorder=1)
            ax.plot(analytic["t"], analytic[a_key], color="black", lw=1.6,
                    label="analytic", zorder=3)
            for run in scheme_runs:
                style = dict(color=colours[run["h"]], lw=1.1, marker="o",
                             ms=marker_size(len(run["t"])),
                             ls="-" if run["usable"] else "--",
                             label=run_label(run), zorder=4, alpha=0.9)
                if r_key == "lambda":
                    # Row k is the average force over (t_{k-1}, t_k]; row 0
                    # acts on no interval.
                    t, lam = run["t"][1:], run["lambda"][1:]
                    ax.plot(t, np.clip(lam, lam_bottom, lam_top),
                            drawstyle="steps-pre", **style)
                    over = np.isfinite(lam) & (lam > lam_top)
                    if np.any(over):
                        ax.plot(t[over], np.full(over.sum(), lam_top),
                                ls="none", marker="^", ms=7,
                                color=colours[run["h"]], clip_on=False,
                                zorder=5)
                else:
                    ax.plot(run["t"], run[r_key], **style)
            ax.grid(True, lw=0.4, alpha=0.5)
            if col == 0:
                ax.set_ylabel(ylabel)
            if row == 0:
                ax.set_title(scheme_title(scheme), fontsize=13,
                             fontweight="bold", pad=30)
            if row == 3:
                ax.set_xlabel(T_LABEL)
                ax.set_title(
                    rf"$\lambda$ axis limited to $\leq${lambda_factor:g}"
                    rf"$\times$ {lam_basis}" "\n"
                    "steps: interval averages over (t$_{k-1}$, t$_k$]; "
                    "▲: off-scale knot (impact impulse / h)",
                    fontsize=8.5)
        if not scheme_runs:
            axes[0][col].text(0.5, 0.5, "no runs", transform=axes[0][col]
                              .transAxes, ha="center", va="center")
        handles, _ = axes[0][col].get_legend_handles_labels()
        axes[0][col].legend(loc="lower center", bbox_to_anchor=(0.5, 1.0),
                            ncol=min(len(handles), 4), fontsize=9,
                            frameon=False, handlelength=2.5)
    axes[3][0].set_ylim(lam_bottom, lam_top * 1.0)
    axes[0][0].set_xlim(0.0, duration)
    fig.suptitle("Passive 1D hopper: discrete solutions vs analytic solution "
                 "(grey: analytic stance)", fontsize=14)
    fig.tight_layout()
    return save(fig, directory, FIG2_NAME)


# ---------------------------------------------------------------------------
# Fig. 3: energy.


def _last_finite(values):
    finite = values[np.isfinite(values)]
    return float(finite[-1]) if finite.size else math.nan


def plot_fig3(analytic, runs, duration, directory):
    schemes = scheme_order(runs)
    colours = h_colours([r["h"] for r in runs])
    stance = stance_intervals(analytic)
    e0 = float(analytic["energy"][0])
    normalise = math.isfinite(e0) and abs(e0) > 1e-12
    scale = e0 if normalise else 1.0
    ylabel = r"$E / E_0$" if normalise else r"$E\ [m_0 g l_0]$"

    ncols = max(len(schemes), 1)
    fig = plt.figure(figsize=(6.5 * ncols + 0.5, 10.0))
    grid = fig.add_gridspec(2, ncols, height_ratios=(1.15, 1.0))
    main = fig.add_subplot(grid[0, :])
    lower = [fig.add_subplot(grid[1, c], sharex=main) for c in range(ncols)]
    for c in range(1, ncols):
        lower[c].sharey(lower[0])

    def draw_analytic(ax):
        shade_stance(ax, stance)
        ax.plot(analytic["t"], analytic["energy"] / scale, color="black",
                lw=1.8, label="analytic", zorder=3)

    # Top: each scheme at the reference h, as in the paper's Fig. 3.
    draw_analytic(main)
    used = {}
    for scheme in schemes:
        scheme_runs = [r for r in runs if r["scheme"] == scheme]
        h = pick_reference_h([r["h"] for r in scheme_runs])
        if h is None:
            continue
        used[scheme] = h
        for run in (r for r in scheme_runs if r["h"] == h):
            e = run["energy"] / scale
            label = run_label(run, with_scheme=True)
            if normalise:
                label += f": E(T)/E0 = {_last_finite(e):.3f}"
            main.plot(run["t"], e,
                      color=SCHEME_COLOURS.get(scheme, colours[h]), lw=1.5,
                      marker="o", ms=marker_size(len(run["t"])),
                      ls="-" if run["usable"] else "--", label=label,
                      zorder=4)
    hs_used = sorted(set(used.values()))
    if len(hs_used) == 1:
        h_note = f"h = {format_h(hs_used[0])}"
    elif hs_used:
        h_note = ", ".join(f"{scheme_title(s)} h = {format_h(h)}"
                           for s, h in used.items())
    else:
        h_note = "no runs"
    main.set_title(f"Total energy of the passive 1D hopper ({h_note})",
                   fontsize=13)
    main.set_ylabel(ylabel)
    main.set_xlabel(T_LABEL)
    main.grid(True, lw=0.4, alpha=0.5)
    main.legend(loc="lower left", fontsize=9, framealpha=0.9)

    # Bottom: every h per scheme.
    for c, scheme in enumerate(schemes):
        ax = lower[c]
        draw_analytic(ax)
        for run in sorted((r for r in runs if r["scheme"] == scheme),
                          key=lambda r: r["h"], reverse=True):
            ax.plot(run["t"], run["energy"] / scale, color=colours[run["h"]],
                    lw=1.1, marker="o", ms=marker_size(len(run["t"])),
                    ls="-" if run["usable"] else "--", label=run_label(run),
                    zorder=4, alpha=0.9)
        ax.set_title(f"{scheme_title(scheme)}: all h", fontsize=11)
        ax.set_xlabel(T_LABEL)
        if c == 0:
            ax.set_ylabel(ylabel)
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="best", fontsize=8.5, framealpha=0.9)
    main.set_xlim(0.0, duration)
    fig.tight_layout()
    return save(fig, directory, FIG3_NAME)


# ---------------------------------------------------------------------------


def plot_comparison(directory, out_dir, lambda_factor=3.0):
    """Figs. 2 and 3 of the comparison in `directory`, written into out_dir;
    returns the paths written."""
    comparison = read_comparison(directory)
    analytic = read_analytic(comparison["analytic_csv"])
    runs = [read_run(directory, entry) for entry in comparison["runs"]]
    duration = comparison["duration"]
    if duration is None:
        ends = [analytic["t"][-1]] + [r["t"][-1] for r in runs if r["t"].size]
        duration = float(max(ends))
    if not duration > 0:
        raise InputError("cannot determine a positive duration")
    written = plot_fig2(analytic, runs, duration, out_dir, lambda_factor)
    written += plot_fig3(analytic, runs, duration, out_dir)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Plot the passive-hopper comparison written by "
                    "`ceres_gait compare hopper_passive` as the paper's Fig. 2 "
                    "(trajectories) and Fig. 3 (energy), as PNG and SVG files "
                    "in the comparison directory.")
    parser.add_argument("directory", metavar="DIR",
                        help="comparison directory holding comparison.json, "
                             "the analytic CSV and one directory per run")
    parser.add_argument("--lambda-factor", type=float, default=3.0,
                        metavar="F",
                        help="upper limit of the contact-force axis as a "
                             "multiple of the analytic stance maximum "
                             "(default: 3)")
    args = parser.parse_args(argv)
    if not (math.isfinite(args.lambda_factor) and args.lambda_factor > 0):
        parser.error("--lambda-factor must be a positive number")

    return run_reporting_errors(
        PROG, lambda: plot_comparison(args.directory, args.directory,
                                      args.lambda_factor))


if __name__ == "__main__":
    sys.exit(main())
