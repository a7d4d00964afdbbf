#!/usr/bin/env bash
# Configures and builds ceres_gait (Release) into build/. Extra arguments go to
# the CMake configure step.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$root/build" -j"$(nproc)"
