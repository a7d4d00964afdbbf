"""Reading ceres_gait result files for the plotting scripts.

Shared by plot_passive_hopper.py and plot_active_hopper.py, which read the
result.json of a solve, the comparison.json of `ceres_gait compare` and the
sweep.json of a sweep. The helpers here turn a missing or malformed input into
an InputError whose message fits on one line; the scripts report it on stderr
with exit status 2 (see run_reporting_errors()).

JSON numbers become floats and null (how result.json writes non-finite values)
becomes NaN.
"""

import argparse
import json
import math
import os
import sys

import numpy as np


class InputError(Exception):
    """A missing or malformed input; reported as one line, exit status 2."""


class ArgumentParser(argparse.ArgumentParser):
    """Usage errors as one line on stderr (exit status 2), like input errors;
    --help still prints the full usage."""

    def error(self, message):
        message = " ".join(str(message).split())
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def run_reporting_errors(prog, make_figures, what="figures"):
    """Call make_figures(), which returns the paths it wrote, and print them
    one per line: exit status 0. An InputError is reported as
    "PROG: error: ..." on stderr (status 2), an OSError as "PROG: error:
    cannot write WHAT: ..." (status 1)."""
    try:
        written = make_figures()
    except InputError as e:
        message = " ".join(str(e).split())
        print(f"{prog}: error: {message}", file=sys.stderr)
        return 2
    except OSError as e:
        message = " ".join(str(e).split())
        print(f"{prog}: error: cannot write {what}: {message}",
              file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0


# ---------------------------------------------------------------------------
# Values.


def is_number(value):
    """A finite JSON number (not a boolean)."""
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


def float_or_nan(value):
    """JSON numbers to float; null (non-finite values in result.json) to NaN."""
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"not a number: {value!r}")
    return float(value)


def vector(values, what):
    """A list of numbers (or nulls) to a float array."""
    if not isinstance(values, list):
        raise InputError(f"{what} is not an array")
    try:
        return np.array([float_or_nan(v) for v in values], dtype=float)
    except ValueError as e:
        raise InputError(f"{what}: {e}") from None


def matrix(rows, columns, what):
    """A list of rows (lists) to an (n, columns) float array."""
    if not isinstance(rows, list):
        raise InputError(f"{what} is not an array")
    out = np.full((len(rows), columns), math.nan)
    for k, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != columns:
            raise InputError(f"{what}[{k}] is not an array of {columns} "
                             f"values")
        try:
            out[k] = [float_or_nan(v) for v in row]
        except ValueError as e:
            raise InputError(f"{what}[{k}]: {e}") from None
    return out


# ---------------------------------------------------------------------------
# Files.


def load_json(path, what):
    """The parsed JSON file at path; `what` names it in the messages."""
    if not os.path.isfile(path):
        raise InputError(f"{what} not found: {path}")
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read {what} {path}: {e}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"malformed {what} {path}: {e}") from None
    except ValueError as e:  # e.g. an integer too long to convert
        raise InputError(f"malformed {what} {path}: {e}") from None


def load_result(directory):
    """DIRECTORY/result.json as (root object, where): `where` starts the
    messages about its content, "malformed result.json PATH"."""
    path = os.path.join(directory, "result.json")
    root = load_json(path, "result.json")
    where = f"malformed result.json {path}"
    if not isinstance(root, dict):
        raise InputError(f"{where}: not an object")
    return root, where


def require_trajectory_keys(traj, keys, where):
    """Every key present in the trajectory object of a result.json."""
    for key in keys:
        if key not in traj:
            raise InputError(f"{where}: trajectory.{key} is missing")


def trajectory_vector(traj, key, where):
    """trajectory.KEY of a result.json (one value per knot) as an array."""
    return vector(traj[key], f"{where}: trajectory.{key}")


def trajectory_matrix(traj, key, columns, where):
    """trajectory.KEY of a result.json (one row of `columns` values per knot)
    as an (n, columns) array."""
    return matrix(traj[key], columns, f"{where}: trajectory.{key}")


def check_trajectory_lengths(n, arrays, where):
    """Every array has one row per knot (n)."""
    if any(len(a) != n for a in arrays):
        raise InputError(f"{where}: trajectory arrays differ in length")
