#!/usr/bin/env bash
# The biped study of the paper's section III-C (Figs. 6-7): `ceres_gait solve
# biped` at v = 0.3, 0.65 and 1.0 with both schemes (N = 40), each from
# RESTARTS generic starts (default 3) solved two at a time, then the table of
# gaits (scripts/gait_table.py) and, per scheme, Figs. 6 and 7 under
# out/biped/<scheme>/. About 25 minutes on 2 cores with 3 starts (2.5 minutes
# per speed with backward Euler, 5.5-7 with the partial trapezoidal scheme).
#   scripts/run_biped.sh [RESTARTS] [SPEEDS...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
restarts="${1:-3}"
shift || true
speeds=("$@")
[ "${#speeds[@]}" -gt 0 ] || speeds=(0.3 0.65 1.0)
bash scripts/setup.sh
bash scripts/build.sh -DBUILD_TESTING=OFF
python=/usr/bin/python3
status=0
dirs=()
for scheme in backward_euler partial_trapezoid; do
  scheme_dirs=()
  for speed in "${speeds[@]}"; do
    dir="out/biped/${scheme}/v${speed}"
    echo "== biped, v = ${speed}, ${scheme}"
    build/ceres_gait solve biped --speed="$speed" --scheme="$scheme" \
      --restarts="$restarts" --jobs=2 --output_dir="$dir" || status=$?
    [ -f "$dir/result.json" ] && scheme_dirs+=("$dir")
  done
  if [ "${#scheme_dirs[@]}" -gt 0 ]; then
    "$python" scripts/plot_biped.py gait "out/biped/${scheme}" "${scheme_dirs[@]}"
    dirs+=("${scheme_dirs[@]}")
  fi
done
"$python" scripts/gait_table.py "${dirs[@]}"
exit "$status"
