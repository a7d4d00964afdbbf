#!/usr/bin/env bash
#SBATCH --job-name=ceres_gait_sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=24:00:00
# A sharded speed sweep on a Slurm cluster: a job array with one task per
# shard of the speed grid, each running `ceres_gait sweep --shard=I/SHARDS`,
# and a merge job that starts when every task has ended well and joins the
# parts into one sweep.json.
#
# Submit from a login node (the script submits itself with sbatch):
#
#   scripts/slurm_sweep.sh [-n SHARDS] [-o OUT_DIR] [-t TOOL]
#                          [-s "SBATCH OPTIONS"] [--] PROBLEM [SWEEP_FLAGS...]
#
#   -n SHARDS   array tasks, one shard each (default 4; at most the number of
#               speeds)
#   -o OUT_DIR  the sweep's directory, on a file system every node sees
#               (default out/<PROBLEM>_sweep)
#   -t TOOL     the ceres_gait binary (default: ceres_gait on the PATH)
#   -s OPTIONS  more sbatch options for both jobs, e.g. "--partition=long
#               --time=48:00:00" (the #SBATCH lines above are the defaults:
#               2 cores per task, 24 hours)
#   PROBLEM and SWEEP_FLAGS go to every shard: e.g. biped
#   --speeds=0.1:1.3:0.05 --knots=40 --num_threads=2 (see `ceres_gait --help`).
#
# It submits
#   sbatch --array=0-(SHARDS-1) slurm_sweep.sh ...   task T solves shard
#       T+1 of SHARDS: ceres_gait sweep PROBLEM --shard=$((T+1))/SHARDS
#       --output_dir=OUT_DIR SWEEP_FLAGS, writing
#       OUT_DIR/sweep_shard<T+1>of<SHARDS>.json and its candidates
#       <scheme>/v<speed>/<start>/ (a resubmitted task resumes them);
#   sbatch --dependency=afterok:<array job> slurm_sweep.sh ...   the merge:
#       ceres_gait sweep --merge OUT_DIR/sweep_shard*of<SHARDS>.json
#       --output_dir=OUT_DIR, writing OUT_DIR/sweep.json for
#       `ceres_gait plot` and `ceres_gait report`.
# and prints both job ids. Slurm's logs: OUT_DIR/slurm-<job>_<task>.out and
# OUT_DIR/slurm-<job>-merge.out. A task whose sweep has a point that is not
# usable (exit 1) still ends well: the merge's exit status reports it.
#
# What sharding changes against one unsharded run: no continuation chain
# crosses a shard boundary, each shard begins its chains from generic starts
# at its block's ends; the merged points have the same gaits and a cost of
# transport that differs by a few percent either way (measured -2.2 % to
# +1.1 % on a 6-speed biped sweep in 2 shards: the table is in
# scripts/parallel_sweep.sh). Compare two sweeps with
# scripts/compare_sweeps.py.
set -euo pipefail
# Slurm runs a copy of this script from its spool directory: the jobs find
# the other scripts through CERES_GAIT_SLURM_SCRIPTS, set at submission.
# shellcheck source=sweep_arguments.sh
. "${CERES_GAIT_SLURM_SCRIPTS:-$(dirname "$0")}/sweep_arguments.sh"

# The job bodies, run by Slurm on a compute node.
if [ "${CERES_GAIT_SLURM_STAGE:-}" = shard ]; then
  # The arguments are the sweep flags; the rest is in the environment.
  status=0
  "$CERES_GAIT_SLURM_TOOL" sweep "$CERES_GAIT_SLURM_PROBLEM" \
    --shard="$((SLURM_ARRAY_TASK_ID + 1))/$CERES_GAIT_SLURM_SHARDS" \
    --output_dir="$CERES_GAIT_SLURM_OUT_DIR" "$@" || status=$?
  [ "$status" -le 1 ] || exit "$status"
  exit 0
fi
if [ "${CERES_GAIT_SLURM_STAGE:-}" = merge ]; then
  sweep_parts "$CERES_GAIT_SLURM_OUT_DIR" "$CERES_GAIT_SLURM_SHARDS"
  exec "$CERES_GAIT_SLURM_TOOL" sweep --merge "${parts[@]}" \
    --output_dir="$CERES_GAIT_SLURM_OUT_DIR"
fi

shards=4
extra=""
parse_sweep_arguments "$0" s "$@"
sbatch_options="$extra"
require_program "$0" sbatch "run on a Slurm login node"
mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"
# The tool as an absolute path: the jobs may start in another directory.
if [[ "$tool" == */* ]]; then
  tool="$(cd "$(dirname "$tool")" && pwd)/$(basename "$tool")"
else
  tool="$(command -v "$tool")" || {
    echo "slurm_sweep.sh: $tool not found" >&2
    exit 2
  }
fi
CERES_GAIT_SLURM_SCRIPTS="$(cd "$(dirname "$0")" && pwd)"
script="$CERES_GAIT_SLURM_SCRIPTS/$(basename "$0")"
export CERES_GAIT_SLURM_SCRIPTS CERES_GAIT_SLURM_TOOL="$tool" \
  CERES_GAIT_SLURM_SHARDS="$shards" CERES_GAIT_SLURM_OUT_DIR="$out_dir" \
  CERES_GAIT_SLURM_PROBLEM="$problem"

# shellcheck disable=SC2086  # the sbatch options are words
array_job="$(CERES_GAIT_SLURM_STAGE=shard sbatch --parsable --export=ALL \
  --array="0-$((shards - 1))" --chdir="$out_dir" \
  --output="$out_dir/slurm-%A_%a.out" $sbatch_options \
  "$script" "${sweep_flags[@]}")"
array_job="${array_job%%;*}"  # "id;cluster" on a federation
# shellcheck disable=SC2086
merge_job="$(CERES_GAIT_SLURM_STAGE=merge sbatch --parsable --export=ALL \
  --dependency="afterok:$array_job" --chdir="$out_dir" --cpus-per-task=1 \
  --job-name=ceres_gait_merge --output="$out_dir/slurm-%j-merge.out" \
  $sbatch_options "$script")"
merge_job="${merge_job%%;*}"
echo "submitted shards: job array $array_job (tasks 0-$((shards - 1))), merge: job $merge_job"
echo "the merged sweep: $out_dir/sweep.json"
