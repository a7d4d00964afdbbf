#!/usr/bin/env bash
# A sharded speed sweep on one machine with GNU parallel (Debian package
# parallel): the speed grid cut into SHARDS contiguous blocks, each solved by
# its own `ceres_gait sweep --shard=I/SHARDS`, JOBS of them at a time, then
# the parts joined into one sweep.json.
#
#   scripts/parallel_sweep.sh [-n SHARDS] [-j JOBS] [-o OUT_DIR] [-t TOOL]
#                             [--] PROBLEM [SWEEP_FLAGS...]
#
#   -n SHARDS   shards (default 2; at most the number of speeds)
#   -j JOBS     shards run at a time (default: the number of cores)
#   -o OUT_DIR  the sweep's directory (default out/<PROBLEM>_sweep)
#   -t TOOL     the ceres_gait binary (default: ceres_gait on the PATH)
#   PROBLEM and SWEEP_FLAGS go to every shard: e.g. biped
#   --speeds=0.1:1.3:0.05 --knots=40 (see `ceres_gait --help`).
#
# All shards write into OUT_DIR: their candidate directories
# (<scheme>/v<speed>/<start>/) do not overlap, each writes its part
# OUT_DIR/sweep_shard<I>of<SHARDS>.json and its log
# OUT_DIR/shard<I>of<SHARDS>.log, and a rerun resumes every candidate already
# solved. Then `ceres_gait sweep --merge` writes OUT_DIR/sweep.json, which
# `ceres_gait plot OUT_DIR` and `ceres_gait report OUT_DIR` read. In one line
# (4 shards, 4 at a time):
#
#   parallel --will-cite ceres_gait sweep biped --shard={}/4 \
#       --output_dir=out/biped_sweep ::: 1 2 3 4 &&
#   ceres_gait sweep --merge out/biped_sweep/sweep_shard*of4.json \
#       --output_dir=out/biped_sweep
#
# What sharding changes: each shard runs the upward and the downward
# continuation chain inside its own block only, beginning both from generic
# starts at the block's ends, and its neighbour passes see only its block.
# No warm start crosses a shard boundary, so the merged sweep is not the
# unsharded one: the same gaits, other local optima of the cost of
# transport, better or worse. Measured (biped, N = 12, backward Euler,
# --restarts=0, v = 0.3:0.8:0.1; unsharded 208 s, 2 shards 140 s on 2 cores):
#
#   speed  unsharded COT (start)        2 shards merged (start)   difference
#   0.3    0.08494 elastic_walking      0.08416 (down_relaxed)    -0.92 %
#   0.4    0.10286 walking              0.10365 (down)            +0.77 %
#   0.5    0.12985 elastic_walking      0.12923 (generic)         -0.48 %
#   0.6    0.16626 elastic_walking      0.16266 (generic)         -2.17 %
#   0.7    0.19514 running              0.19720 (down)            +1.06 %
#   0.8    0.21988 running              0.21988 (generic)          0.00 %
#
# The gait label is the same at every speed; the COT differs by -2.2 % to
# +1.1 %, the size of the spread between the starts of one speed (the
# biped's landscape is rugged: the unsharded sweep is itself not the lower
# envelope). A second pass, the unsharded sweep run over OUT_DIR after the
# merge (it reuses every shard's candidate of the same start and solves the
# warm starts across the boundaries: 10 of 31 candidates, 48 s), does not
# give the unsharded points either (-0.9 % to +1.9 %), since the candidates
# it reuses were warm-started from other solutions; merged with the shards'
# sweep (`ceres_gait sweep --merge`, the better point per speed) it gives
# -2.2 % to +0.7 %. tests/scripts/parallel_sweep_test.sh measures a 2-speed
# sweep both ways on every test run (there the shards' points equal the
# unsharded ones, whose winners are the generic starts) and prints the
# table of scripts/compare_sweeps.py.
#
# Exit status: that of the merge (0 every point usable, 1 a point not
# usable), 2 on a usage error, or that of the first shard that failed with
# an input or runtime error (>= 2; its log names it).
set -euo pipefail

# shellcheck source=sweep_arguments.sh
. "$(dirname "$0")/sweep_arguments.sh"
shards=2
jobs="$(nproc)"
parse_sweep_arguments "$0" j "$@"
jobs="${extra:-$jobs}"
require_program "$0" parallel "GNU parallel: apt-get install parallel"
mkdir -p "$out_dir"

# One shard: its output in its log; exit 1 (solved, a point not usable) is
# not a failure, the merge reports it.
# shellcheck disable=SC2016  # expanded by the shard's bash
shard_command='"$0" sweep "$1" --shard="$2/$3" --output_dir="$4" "${@:5}" \
  >"$4/shard$2of$3.log" 2>&1; status=$?; [ $status -le 1 ] || \
  { echo "shard $2/$3 failed (exit $status), see $4/shard$2of$3.log" >&2; \
    exit $status; }'
seq 1 "$shards" |
  parallel --will-cite --quote --jobs "$jobs" --halt now,fail=1 \
    bash -c "$shard_command" "$tool" "$problem" {} "$shards" "$out_dir" \
    "${sweep_flags[@]}"

sweep_parts "$out_dir" "$shards"
exec "$tool" sweep --merge "${parts[@]}" --output_dir="$out_dir"
