#!/usr/bin/env bash
# Installs what is missing, builds everything (Release, with tests) and runs
# the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
bash scripts/build.sh -DBUILD_TESTING=ON
cd build
ctest -j"$(nproc)" --output-on-failure --timeout 600
