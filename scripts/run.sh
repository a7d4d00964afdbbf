#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the built-in
# default studies, printing their tables and writing their figures under out/:
#   out/biped_sweep/  the biped's optimal gait against speed, both schemes,
#       N = 40, over the paper's grid v = 0.1 ... 1.3 step 0.05 (about 3
#       minutes on 2 cores): the table of speed, gait and COT with the
#       transitions found, Figs. 6-9 and an animation of each gait shown
#       (paper Figs. 6-9);
#   out/hopper_passive_comparison/  the passive hopper with both schemes at
#       h = 0.5 ... 0.02 against the analytic solution (paper Figs. 2-3);
#   out/hopper_active/  the optimal hop and stand of the active hopper with
#       both schemes (Fig. 4);
#   out/hopper_hop_sweep/  positive work against apex height, both schemes
#       and the multiple-shooting reference per height (Fig. 5).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
bash scripts/build.sh -DBUILD_TESTING=OFF
python=/usr/bin/python3
status=0

echo "== Biped: optimal gait against speed (N = 40, both schemes)"
build/ceres_gait sweep biped --jobs=2 --output_dir=out/biped_sweep ||
  status=$?
if [ -f out/biped_sweep/sweep.json ]; then
  build/ceres_gait plot out/biped_sweep || status=$?
fi

echo "== Passive hopper: both schemes against the analytic solution"
build/ceres_gait compare hopper_passive \
  --output_dir=out/hopper_passive_comparison || status=$?
if [ -f out/hopper_passive_comparison/comparison.json ]; then
  "$python" scripts/plot_passive_hopper.py out/hopper_passive_comparison
fi

echo "== Active hopper: optimal hop and stand (N = 40)"
active_dirs=()
for problem in hopper_hop hopper_stand; do
  for scheme in backward_euler partial_trapezoid; do
    dir="out/hopper_active/${problem}_${scheme}"
    build/ceres_gait solve "$problem" --scheme="$scheme" \
      --output_dir="$dir" || status=$?
    active_dirs+=("$dir")
  done
done
"$python" scripts/plot_active_hopper.py trajectories \
  out/hopper_active/fig4_active_hopper "${active_dirs[@]}"

echo "== Active hopper: positive work against apex height, with the reference"
build/ceres_gait sweep hopper_hop --reference=shooting \
  --output_dir=out/hopper_hop_sweep || status=$?
if [ -f out/hopper_hop_sweep/sweep.json ]; then
  "$python" scripts/plot_active_hopper.py sweep out/hopper_hop_sweep
fi
exit "$status"
