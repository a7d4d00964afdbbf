#!/usr/bin/env bash
# Runs scripts/parallel_sweep.sh with GNU parallel: a small biped speed sweep
# (N = 12, backward Euler, v = 0.4 and 0.5, generic starts only where the
# chains begin) in 2 shards, 2 at a time, merged; then the same sweep
# unsharded, and prints the point-by-point comparison
# (scripts/compare_sweeps.py). Checks: both part files with one speed each,
# the merged sweep.json with both speeds, every point usable with its result
# directory, the same schemes and speeds as the unsharded sweep, and the
# measured difference's bound: each shard has one speed and so runs only its
# generic start (generic), which the unsharded sweep
# also runs (the same solves, bit for bit), so no merged point is better than
# the unsharded one, and a point whose unsharded winner is a generic start is
# the same. Skipped (exit 77)
# without GNU parallel.
# Usage: parallel_sweep_test.sh CERES_GAIT SOURCE_DIR
set -euo pipefail
tool="$1"
source_dir="$(cd "$2" && pwd)"
command -v parallel >/dev/null 2>&1 || {
  echo "SKIP: parallel_sweep_test needs GNU parallel (scripts/setup.sh)"
  exit 77
}
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
flags=(--knots=12 --speeds=0.4:0.5:0.1 --schemes=backward_euler --restarts=0)

fail() {
  echo "parallel_sweep_test: $*" >&2
  exit 1
}

"$source_dir/scripts/parallel_sweep.sh" -n 2 -j 2 -o "$work/sharded" \
  -t "$tool" -- biped "${flags[@]}" >"$work/sharded.log" 2>&1 ||
  { cat "$work/sharded.log" >&2; fail "parallel_sweep.sh failed"; }
"$tool" sweep biped "${flags[@]}" --output_dir="$work/unsharded" \
  >"$work/unsharded.log" 2>&1 ||
  { cat "$work/unsharded.log" >&2; fail "the unsharded sweep failed"; }

/usr/bin/python3 "$source_dir/scripts/compare_sweeps.py" \
  "$work/unsharded" "$work/sharded" --names=unsharded,sharded

/usr/bin/python3 - "$work" <<'EOF'
import json
import os
import sys

work = sys.argv[1]


def load(*path):
    with open(os.path.join(work, *path)) as f:
        return json.load(f)


for shard, speed in ((1, 0.4), (2, 0.5)):
    part = load("sharded", f"sweep_shard{shard}of2.json")
    speeds = [p["speed"] for p in part["points"]]
    assert speeds == [speed], f"shard {shard} solved {speeds}"
merged = load("sharded", "sweep.json")["points"]
unsharded = load("unsharded", "sweep.json")["points"]
key = lambda p: (p["scheme"], round(p["speed"], 9))  # noqa: E731
assert sorted(map(key, merged)) == sorted(map(key, unsharded)) == [
    ("backward_euler", 0.4), ("backward_euler", 0.5)], (merged, unsharded)
by_key = {key(p): p for p in unsharded}
for point in merged:
    assert point["usable"], point
    assert os.path.isfile(os.path.join(work, "sharded", point["directory"],
                                       "result.json")), point["directory"]
    full = by_key[key(point)]
    assert full["usable"], full
    # The shard's only candidate, its generic start, is a candidate of the
    # unsharded sweep.
    generic_starts = ["generic"]
    assert [c["start"] for c in point["candidates"]] == generic_starts, point
    assert full["cost_of_transport"] <= point["cost_of_transport"] * (
        1 + 1e-9), (full["cost_of_transport"], point["cost_of_transport"])
    if full["start"] in generic_starts:
        assert full["cost_of_transport"] == point["cost_of_transport"], (
            "the same generic solve differs", full, point)
print("parallel_sweep_test: passed")
EOF
