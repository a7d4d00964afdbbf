#!/usr/bin/env bash
# Tests scripts/slurm_sweep.sh without a cluster: a stand-in sbatch on the
# PATH records each submission and runs a copy of the batch script at once,
# from a directory of its own as Slurm does (an array job once per
# task with SLURM_ARRAY_TASK_ID set, a job with --dependency=afterok:ID only
# when job ID succeeded), and a stand-in ceres_gait records its arguments.
# Checks: 3 shards give one array job of tasks 0-2 running --shard=1/3, 2/3
# and 3/3 with the sweep flags and the output directory, then one merge job
# depending on it that merges the three part files into that directory; a
# shard whose sweep exits 1 (a point not usable) still lets the merge run;
# a shard failing with exit 3 stops it; usage errors exit 2.
# Usage: slurm_sweep_test.sh SOURCE_DIR
set -euo pipefail
source_dir="$(cd "$1" && pwd)"
script="$source_dir/scripts/slurm_sweep.sh"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin"

fail() {
  echo "slurm_sweep_test: $*" >&2
  exit 1
}

cat >"$work/bin/sbatch" <<'EOF'
#!/usr/bin/env bash
# Stand-in sbatch: runs the job now; prints its id (--parsable).
set -u
log="$SBATCH_TEST_LOG"
jobs=0
[ -f "$log.jobs" ] && jobs=$(wc -l <"$log.jobs")
id=$((jobs + 100))
array="" dependency="" chdir="."
while [ $# -gt 0 ]; do
  case "$1" in
    --array=*) array="${1#--array=}" ;;
    --dependency=*) dependency="${1#--dependency=}" ;;
    --chdir=*) chdir="${1#--chdir=}" ;;
    --*) ;;
    *) break ;;
  esac
  shift
done
echo "job $id stage=${CERES_GAIT_SLURM_STAGE:-} array=$array dependency=$dependency" >>"$log"
status=0
if [ -n "$dependency" ]; then
  grep -qx "${dependency#afterok:} 0" "$log.jobs" || status=skipped
fi
# Slurm runs a copy of the batch script from its spool directory.
spool="$(mktemp -d)"
cp "$1" "$spool/slurm_script"
shift
set -- "$spool/slurm_script" "$@"
if [ "$status" = 0 ]; then
  if [ -n "$array" ]; then
    for ((task = ${array%-*}; task <= ${array#*-}; ++task)); do
      (cd "$chdir" && SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_JOB_ID=$id "$@") ||
        status=$?
    done
  else
    (cd "$chdir" && "$@") || status=$?
  fi
fi
rm -rf "$spool"
echo "$id $status" >>"$log.jobs"
echo "$id"
EOF
cat >"$work/bin/fake_ceres_gait" <<'EOF'
#!/usr/bin/env bash
# Stand-in ceres_gait: records its arguments; exits $FAKE_STATUS for a shard.
echo "ceres_gait $*" >>"$SBATCH_TEST_LOG"
case "$*" in *--shard=*) exit "${FAKE_STATUS:-0}" ;; esac
EOF
chmod +x "$work/bin/sbatch" "$work/bin/fake_ceres_gait"
export PATH="$work/bin:$PATH" SBATCH_TEST_LOG="$work/log"

run() {
  rm -f "$work/log" "$work/log.jobs"
  "$script" -n 3 -o "$work/out" -t "$work/bin/fake_ceres_gait" -- \
    biped --speeds=0.3:0.8:0.1 --knots=12 >"$work/stdout"
}

# ---- 3 shards, then the merge ----------------------------------------------
run
out="$work/out"
expected="job 100 stage=shard array=0-2 dependency=
ceres_gait sweep biped --shard=1/3 --output_dir=$out --speeds=0.3:0.8:0.1 --knots=12
ceres_gait sweep biped --shard=2/3 --output_dir=$out --speeds=0.3:0.8:0.1 --knots=12
ceres_gait sweep biped --shard=3/3 --output_dir=$out --speeds=0.3:0.8:0.1 --knots=12
job 101 stage=merge array= dependency=afterok:100
ceres_gait sweep --merge $out/sweep_shard1of3.json $out/sweep_shard2of3.json $out/sweep_shard3of3.json --output_dir=$out"
[ "$(cat "$work/log")" = "$expected" ] ||
  fail "submissions and runs differ:
$(diff <(echo "$expected") "$work/log")"
grep -q "job array 100 (tasks 0-2), merge: job 101" "$work/stdout" ||
  fail "the job ids are not printed: $(cat "$work/stdout")"

# ---- a shard with a point not usable: the merge still runs ------------------
FAKE_STATUS=1 run
grep -q -- "--merge" "$work/log" || fail "exit 1 of a shard stopped the merge"

# ---- a shard that fails: no merge ------------------------------------------
FAKE_STATUS=3 run
! grep -q -- "--merge" "$work/log" || fail "the merge ran after a failed shard"

# ---- usage errors ----------------------------------------------------------
status=0
"$script" -n 0 biped >/dev/null 2>&1 || status=$?
[ "$status" -eq 2 ] || fail "-n 0: exit $status, expected 2"
status=0
"$script" >/dev/null 2>&1 || status=$?
[ "$status" -eq 2 ] || fail "no PROBLEM: exit $status, expected 2"
echo "slurm_sweep_test: passed"
