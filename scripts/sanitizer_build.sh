#!/usr/bin/env bash
# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: configures the one
# instrumented build both use, with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer (any report is an error) and libFuzzer's
# coverage (fuzzer-no-link, harmless outside a fuzzer), into $build_dir
# (default build-sanitize/; set BUILD_DIR to change it).
#
# EIGEN_MALLOC_ALREADY_ALIGNED=1: under AddressSanitizer Eigen otherwise
# switches to its own aligned allocator, which does not match the
# uninstrumented libceres, so Eigen objects that cross into Ceres (the
# GradientChecker's results, the sparse Cholesky) show as a
# heap-buffer-overflow in Eigen's aligned free.
#
# Builds and runs at the lowest priority, one job at a time (SANITIZE_JOBS=N:
# N at a time; a full run with 2 takes about 35 minutes on 2 cores).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$root/build-sanitize}"
sanitizer_flags="-O1 -g -fno-omit-frame-pointer \
-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined \
-DEIGEN_MALLOC_ALREADY_ALIGNED=1"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

# configure_sanitizer_build [CMAKE_ARGS...]
configure_sanitizer_build() {
  nice -n 19 cmake -S "$root" -B "$build_dir" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=None \
    -DCMAKE_CXX_FLAGS="$sanitizer_flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCERES_GAIT_BUILD_FUZZERS=ON "${launcher[@]}" "$@" >/dev/null
}

# build_sanitizer_targets TARGET...
build_sanitizer_targets() {
  nice -n 19 cmake --build "$build_dir" -j"${SANITIZE_JOBS:-1}" --target "$@"
}
