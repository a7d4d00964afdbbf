#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the built-in
# default study — the passive hopper with both schemes at h = 0.5 ... 0.02
# against the analytic solution (paper Figs. 2-3) — then prints its table and
# writes its figures into out/hopper_passive_comparison/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
bash scripts/build.sh -DBUILD_TESTING=OFF
status=0
build/ceres_gait compare hopper_passive \
  --output_dir=out/hopper_passive_comparison "$@" || status=$?
if [ -f out/hopper_passive_comparison/comparison.json ]; then
  /usr/bin/python3 scripts/plot_passive_hopper.py out/hopper_passive_comparison
fi
exit "$status"
