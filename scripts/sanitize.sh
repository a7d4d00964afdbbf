#!/usr/bin/env bash
# Builds the library and the test suite with AddressSanitizer and
# UndefinedBehaviorSanitizer (clang; scripts/sanitizer_build.sh, into
# build-sanitize/ unless BUILD_DIR is set) and runs the suite there; any
# sanitizer report fails its test. Runs at the lowest priority, one job at a
# time unless SANITIZE_JOBS is set.
#
#   scripts/sanitize.sh [CTEST_ARGS...]
#
# Instrumented code runs several times slower, so by default the slow
# end-to-end and solve tests are left out (CERES_GAIT_SANITIZE_EXCLUDE, a
# ctest -E regex; set it empty to run everything, e.g. overnight); the
# parsers, residuals, models, the reliability tests and the CLI's input
# errors are in. Extra arguments go to ctest (e.g. -R Reliability).
set -euo pipefail
source "$(dirname "$0")/sanitizer_build.sh"
exclude="${CERES_GAIT_SANITIZE_EXCLUDE-\
SpeedSweep|[Ss]weep|Biped.*Solve|Refine|Compare|MeshContinuation|Homotopy|\
ActiveHopper|IpoptGaitSolver|bench_flags|install|Clang|format}"
configure_sanitizer_build -DBUILD_TESTING=ON
build_sanitizer_targets all
cd "$build_dir"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
nice -n 19 ctest -j"${SANITIZE_JOBS:-1}" --timeout 1800 --output-on-failure \
  ${exclude:+-E "$exclude"} "$@"
