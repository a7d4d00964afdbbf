#!/bin/bash
# End-to-end checks of ceres_gait_bench's flags on the passive hopper (a
# fraction of a second per solve): bad values are one-line errors with exit
# code 2; --seeds reports the cost of every usable repetition; with IPOPT,
# --cross_starts adds the two cross-started rows.
# Usage: bench_flags_test.sh BENCH_BINARY HAVE_IPOPT(0|1)
set -u
bench="$1"
have_ipopt="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

for bad in --seeds=maybe --cross_starts=-1 --cross_starts=nan --no_such_flag=1; do
  "$bench" --problem=hopper_passive --time_steps=0.1 --schemes=backward_euler --repetitions=1 "$bad" \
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

if [ "$have_ipopt" = 1 ]; then
  "$bench" --problem=hopper_passive --time_steps=0.1 --schemes=backward_euler --repetitions=1 \
      --solvers=ceres,ipopt --cross_starts=1e-8 >"$out/stdout" 2>"$out/stderr" ||
    fail "--cross_starts run failed: $(cat "$out/stderr")"
  grep -Eq '^ceres<ipopt .* yes ' "$out/stdout" || fail "no usable ceres<ipopt row"
  grep -Eq '^ipopt<ceres .* yes ' "$out/stdout" || fail "no usable ipopt<ceres row"
  for row in "ceres<ceres" "ipopt<ipopt"; do
    grep -Eq "^$row .* yes " "$out/stdout" || fail "no usable $row row"
  done
fi
echo "bench flags: ok"
