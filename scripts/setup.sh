#!/usr/bin/env bash
# Installs the Debian packages ceres_gait needs to build, test and plot.
# Idempotent: installs only what is missing. Runs apt-get as root, or through
# sudo otherwise.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git clang-format
  libceres-dev libeigen3-dev libsuitesparse-dev
  libgoogle-glog-dev libgflags-dev libgtest-dev
  nlohmann-json3-dev libyaml-cpp-dev
  coinor-libipopt-dev  # optional: the IPOPT peer of bench/ (MUMPS)
  python3 python3-matplotlib python3-numpy python3-pil
  chromium  # optional: the headless browser of the report test (skipped without it)
  parallel  # optional: GNU parallel, for scripts/parallel_sweep.sh (its test is skipped without it)
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null |
      grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
