#!/usr/bin/env python3
"""Checks that the library's includes go only downwards through its layers.

Every library file lives in ceres_gait/<layer>/ (or is the umbrella header
ceres_gait/ceres_gait.h, above every layer). A file may include headers of its
own layer and of the layers below it, never of a layer above. The command
line (apps/) sits above the library, and nothing in ceres_gait/ may include
it. Prints each offending include and exits 1; exits 0 when there is none.

Usage: check_layers.py [SOURCE_DIR]
"""
import os
import re
import sys

# Lowest first. A new layer is added here and in CMakeLists.txt.
LAYERS = [
    "numerics",       # Eigen types, Cholesky and supernodal LDL^T, RK4, smooth max
    "models",         # hopper, biped, kinematics, contact dynamics, catalogue
    "residuals",      # one Ceres functor per file
    "solvers",        # constraint set, optimisers on Ceres residual blocks
    "transcription",  # problem spec, trajectory, the gait NLP
    "shooting",       # multiple shooting, hybrid simulation, resimulation
    "analysis",       # gait analysis, transitions, analytic hopper
    "homotopy",       # the relaxation homotopy over a GaitProblem, multi-start
    "io",             # result reader and writer, atomic files
    "studies",        # sweeps, comparisons, the shooting refinement
]
UMBRELLA = "ceres_gait/ceres_gait.h"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)


def rank(path):
    """The layer index of a project path, or None for a path outside them."""
    if path == UMBRELLA:
        return len(LAYERS)
    parts = path.split("/")
    if parts[0] == "apps":
        return len(LAYERS) + 1
    if parts[0] == "ceres_gait" and len(parts) == 3 and parts[1] in LAYERS:
        return LAYERS.index(parts[1])
    return None


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    problems = []
    checked = 0
    for top in ("ceres_gait", "apps"):
        for folder, _, names in os.walk(os.path.join(root, top)):
            for name in sorted(names):
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.relpath(os.path.join(folder, name), root)
                own = rank(path)
                if own is None:
                    problems.append(f"{path}: not in a layer of {LAYERS}")
                    continue
                checked += 1
                with open(os.path.join(root, path), encoding="utf-8") as f:
                    text = f.read()
                for included in INCLUDE.findall(text):
                    other = rank(included)
                    if other is None:
                        if included.split("/")[0] in ("ceres_gait", "apps"):
                            problems.append(f"{path}: includes {included}, "
                                            "which is in no layer")
                        continue
                    if other > own:
                        problems.append(f"{path}: includes {included} "
                                        "from a higher layer")
    for line in problems:
        print(line)
    print(f"check_layers: {checked} files, {len(problems)} offending includes")
    return 1 if problems or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
