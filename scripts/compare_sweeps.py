#!/usr/bin/env python3
"""Compare two speed sweeps point by point, e.g. a merged sharded sweep
(scripts/parallel_sweep.sh, scripts/slurm_sweep.sh) against the unsharded
one.

  compare_sweeps.py SWEEP_A SWEEP_B [--names=A,B]

Each SWEEP is a directory holding sweep.json, or a sweep file. Prints one
Markdown table row per scheme and speed found in either: the gait label,
cost of transport and winning start of each, and the relative difference
(COT_B - COT_A) / COT_A in percent; then the number of points that differ
by more than 1e-9 relative and the largest difference. A point missing from
one sweep, or not usable in it, is shown as such.

Exit status: 0 (also when the sweeps differ), 2 with a one-line message on
stderr when a sweep is missing or malformed.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
_dont_write_bytecode = sys.dont_write_bytecode
sys.dont_write_bytecode = True
try:
    from result_files import (  # noqa: E402
        ArgumentParser, InputError, is_number, load_json)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode

SAME = 1e-9


def read_points(sweep):
    """{(scheme, speed rounded to 1e-9): point} of a speed sweep."""
    path = os.path.join(sweep, "sweep.json") if os.path.isdir(sweep) else sweep
    root = load_json(path, "sweep file")
    if not isinstance(root, dict) or not isinstance(root.get("points"), list):
        raise InputError(f"{path}: points is missing")
    points = {}
    for i, point in enumerate(root["points"]):
        if not (isinstance(point, dict) and isinstance(point.get("scheme"), str)
                and is_number(point.get("speed"))):
            raise InputError(f"{path}: points[{i}] has no scheme and speed")
        points[(point["scheme"], round(point["speed"], 9))] = point
    return points


def cells(point):
    """Gait, COT and start of a point (dashes when missing)."""
    if point is None:
        return "missing", "-", "-"
    gait = point.get("gait", {})
    label = gait.get("label", "?") if isinstance(gait, dict) else "?"
    cot = point.get("cost_of_transport")
    cot_text = f"{cot:.5f}" if is_number(cot) else "-"
    if point.get("usable") is not True:
        cot_text += " (not usable)"
    return label, cot_text, str(point.get("start", "-"))


def difference(a, b):
    """(COT_B - COT_A) / COT_A of two usable points, else None."""
    if a is None or b is None or a.get("usable") is not True \
            or b.get("usable") is not True:
        return None
    cot_a, cot_b = a.get("cost_of_transport"), b.get("cost_of_transport")
    if not (is_number(cot_a) and is_number(cot_b)) or cot_a == 0:
        return None
    return (cot_b - cot_a) / cot_a


def comparison_table(sweep_a, sweep_b, names=("A", "B")):
    a, b = read_points(sweep_a), read_points(sweep_b)
    name_a, name_b = names
    lines = [f"| scheme | speed | gait {name_a} | COT {name_a} | start "
             f"{name_a} | gait {name_b} | COT {name_b} | start {name_b} | "
             f"difference |",
             "|---|---|---|---|---|---|---|---|---|"]
    differing = 0
    largest = 0.0
    for key in sorted(set(a) | set(b)):
        change = difference(a.get(key), b.get(key))
        if change is None:
            differing += 1
            change_text = "-"
        else:
            if abs(change) > SAME:
                differing += 1
            largest = max(largest, abs(change))
            change_text = f"{100 * change:+.2f} %"
        lines.append("| " + " | ".join(
            (key[0], f"{key[1]:g}") + cells(a.get(key)) + cells(b.get(key))
            + (change_text,)) + " |")
    lines.append(f"{differing} of {len(set(a) | set(b))} points differ; "
                 f"largest |difference| {100 * largest:.2f} %")
    return "\n".join(lines)


def main(argv):
    parser = ArgumentParser(
        prog="compare_sweeps.py",
        description="Compare two speed sweeps point by point.")
    parser.add_argument("sweep_a")
    parser.add_argument("sweep_b")
    parser.add_argument("--names", default="A,B",
                        help="the two columns' names, comma-separated")
    args = parser.parse_args(argv)
    names = args.names.split(",")
    if len(names) != 2:
        parser.error("--names: give two names, comma-separated")
    try:
        print(comparison_table(args.sweep_a, args.sweep_b, names))
    except InputError as e:
        print(f"compare_sweeps.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
