#!/bin/bash
# End-to-end checks of ceres_gait_bench's flags on the passive hopper (a
# fraction of a second per solve): bad values are one-line errors with exit
# code 2; --seeds reports the cost of every usable repetition; with IPOPT,
# --cross_starts adds the two cross-started rows, and the comparison of two
# solves stopped at --time_limit shows no ratio.
# Usage: bench_flags_test.sh BENCH_BINARY HAVE_IPOPT(0|1)
set -u
bench="$1"
have_ipopt="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

for bad in --seeds=maybe --cross_starts=-1 --cross_starts=nan --no_such_flag=1 \
    --time_limit=-1 --time_limit=nan "--time_limit=5 --cross_starts=1e-8"; do
  # shellcheck disable=SC2086  # $bad may hold two flags
  "$bench" --problem=hopper_passive --time_steps=0.1 --schemes=backward_euler --repetitions=1 $bad \
      >"$out/stdout" 2>"$out/stderr"
  rc=$?
  [ "$rc" -eq 2 ] || fail "$bad: exit code $rc, expected 2"
  [ "$(wc -l <"$out/stderr")" -eq 1 ] || fail "$bad: not a one-line error"
done

"$bench" --problem=hopper_passive --time_steps=0.1 --schemes=backward_euler --repetitions=2 --seeds \
    --json="$out/rows.json" >"$out/stdout" 2>"$out/stderr" ||
  fail "--seeds run failed: $(cat "$out/stderr")"
grep -q "seeds 0-1: 2 usable" "$out/stdout" || fail "no seeds line"
/usr/bin/python3 - "$out/rows.json" <<'PY' || fail "usable_costs in the JSON"
import json, sys
rows = json.load(open(sys.argv[1]))
assert len(rows) == 1 and len(rows[0]["usable_costs"]) == 2, rows
PY

# --time_limit: a solve inside it is measured as without it (in a child
# process); one stopped at it is a row marked stopped, and the finer grid of
# the same solver and scheme is skipped.
"$bench" --problem=hopper_passive --time_steps=0.1 --schemes=backward_euler --repetitions=1 \
    --time_limit=60 --json="$out/limited.json" >"$out/stdout" 2>"$out/stderr" ||
  fail "--time_limit run failed: $(cat "$out/stderr")"
grep -Eq '^ceres_gait .* yes ' "$out/stdout" || fail "no usable row under --time_limit"
grep -q "time/N: one N only" "$out/stdout" || fail "a growth claimed from one N"
/usr/bin/python3 - "$out/limited.json" <<'PY' || fail "the time-limited row in the JSON"
import json, sys
rows = json.load(open(sys.argv[1]))
assert len(rows) == 1 and rows[0]["usable"] and rows[0]["iterations"] > 0, rows
assert rows[0]["stopped_at_time_limit"] is False, rows
PY
"$bench" --problem=hopper_passive --time_steps=0.1,0.05 --schemes=backward_euler --repetitions=2 \
    --time_limit=0.001 --json="$out/stopped.json" >"$out/stdout" 2>"$out/stderr" ||
  fail "--time_limit=0.001 run failed: $(cat "$out/stderr")"
grep -q "stopped at the time limit" "$out/stdout" || fail "no stopped row"
grep -q "skipped: stopped at N = " "$out/stdout" || fail "the finer grid was not skipped"
! grep -qi nan "$out/stdout" || fail "nan printed for a stopped solve: $(grep -i nan "$out/stdout")"
/usr/bin/python3 - "$out/stopped.json" <<'PY' || fail "the stopped row in the JSON"
import json, sys
rows = json.load(open(sys.argv[1]))
assert len(rows) == 1 and rows[0]["stopped_at_time_limit"] is True, rows
assert not rows[0]["usable"], rows
PY

if [ "$have_ipopt" = 1 ]; then
  "$bench" --problem=hopper_passive --time_steps=0.1 --schemes=backward_euler --repetitions=1 \
      --solvers=ceres_gait,ipopt --cross_starts=1e-8 >"$out/stdout" 2>"$out/stderr" ||
    fail "--cross_starts run failed: $(cat "$out/stderr")"
  grep -Eq '^ceres_gait<ipopt .* yes ' "$out/stdout" || fail "no usable ceres_gait<ipopt row"
  grep -Eq '^ipopt<ceres_gait .* yes ' "$out/stdout" || fail "no usable ipopt<ceres_gait row"
  for row in "ceres_gait<ceres_gait" "ipopt<ipopt"; do
    grep -Eq "^$row .* yes " "$out/stdout" || fail "no usable $row row"
  done
  # Both stopped: the comparison has no ratio and no cost difference to show.
  "$bench" --problem=hopper_passive --time_steps=0.1 --schemes=backward_euler --repetitions=1 \
      --solvers=ceres_gait,ipopt --time_limit=0.001 >"$out/stdout" 2>"$out/stderr" ||
    fail "--time_limit=0.001 with both solvers failed: $(cat "$out/stderr")"
  grep -Eq '^  backward_euler .* - +- +- +STOPPED +STOPPED$' "$out/stdout" ||
    fail "the comparison of two stopped solves: $(grep STOPPED "$out/stdout")"
fi
echo "bench flags: ok"
