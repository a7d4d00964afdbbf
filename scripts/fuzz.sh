#!/usr/bin/env bash
# Fuzzes the parsers with libFuzzer: the problem file, result.json (warm
# starts, refine, resimulate), sweep.json (merge, refine SWEEP_DIR), the
# contact sequence of refine --sequence and the command-line flags.
#
#   scripts/fuzz.sh [SECONDS_PER_HARNESS [HARNESS...]]
#
# Builds the harnesses of tests/fuzz/ with clang (the instrumented build of
# scripts/sanitizer_build.sh, in build-sanitize/ unless BUILD_DIR is set),
# then runs each, one at a time at the lowest priority, for
# SECONDS_PER_HARNESS (default 600) from the seed corpus
# tests/fuzz/corpus/<harness>/ (and problems/ and tests/data/ for the
# problem-file and result readers). New inputs go to
# BUILD_DIR/fuzz/corpus/<harness>/ (the committed seeds are not touched); a
# crash, leak, hang (-timeout=10 s per input) or out-of-memory (2 GB) is
# written to BUILD_DIR/fuzz/artifacts/ and fails the script. Prints per
# harness its duration, executions and findings; the libFuzzer log is
# BUILD_DIR/fuzz/<harness>.log. Reproduce a finding with
#   BUILD_DIR/tests/fuzz/<harness> ARTIFACT
set -euo pipefail
source "$(dirname "$0")/sanitizer_build.sh"
seconds="${1:-600}"
shift || true
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  harnesses=(problem_spec_fuzzer result_reader_fuzzer sweep_file_fuzzer
             contact_sequence_fuzzer flags_fuzzer)
fi
configure_sanitizer_build -DBUILD_TESTING=OFF
build_sanitizer_targets "${harnesses[@]}"
mkdir -p "$build_dir/fuzz/artifacts"
status=0
for harness in "${harnesses[@]}"; do
  corpus="$build_dir/fuzz/corpus/$harness"
  log="$build_dir/fuzz/$harness.log"
  mkdir -p "$corpus"
  # The committed seeds, and the project's own files of that kind.
  seeds=("$root/tests/fuzz/corpus/$harness")
  case "$harness" in
    problem_spec_fuzzer) seeds+=("$root/problems" "$root/tests/data") ;;
    result_reader_fuzzer) seeds+=("$root/tests/data") ;;
  esac
  start=$(date +%s)
  harness_status=0
  ASAN_OPTIONS=detect_leaks=1 nice -n 19 \
    "$build_dir/tests/fuzz/$harness" "$corpus" "${seeds[@]}" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -close_fd_mask=1 \
    -artifact_prefix="$build_dir/fuzz/artifacts/$harness-" \
    >"$log" 2>&1 || harness_status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  findings=$(ls "$build_dir/fuzz/artifacts/" | grep -c "^$harness-" || true)
  echo "$harness: $(($(date +%s) - start)) s, ${runs:-?} executions," \
       "exit $harness_status, $findings finding(s)"
  if [ "$harness_status" -ne 0 ]; then
    status=1
    grep -m3 -E "ERROR|SUMMARY|runtime error" "$log" || true
  fi
done
exit $status
