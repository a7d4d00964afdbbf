#!/usr/bin/env bash
# Builds the Debian package of the build tree (cpack -G DEB) and checks that
# it installs and runs from its own files:
#   1. the control fields (package name, version, maintainer, the Python and
#      shared-library Depends) and the files it ships;
#   2. extracted into a fresh prefix (dpkg -x): the installed `ceres_gait
#      solve hopper_hop`, `plot` and `report` run, with the scripts of the
#      prefix (a logging interpreter records which scripts ran), in an
#      environment without the build's variables; pkg-config finds the
#      library and a program compiled and linked with its flags runs;
#   3. installed with dpkg -i and removed with dpkg --purge when running as
#      root and no ceres-gait package or /usr/bin/ceres_gait is on the
#      machine (skipped otherwise): the machine is left as it was.
# Usage: run_deb_test.sh BUILD_DIR
set -euo pipefail
build_dir="$(cd "$1" && pwd)"
work="$(mktemp -d)"
installed_by_test=0
cleanup() {
  if [ "$installed_by_test" = 1 ]; then
    dpkg --purge ceres-gait >/dev/null 2>&1 || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

fail() {
  echo "run_deb_test: $*" >&2
  exit 1
}

# ---- 1. the package --------------------------------------------------------
if ! cpack -G DEB --config "$build_dir/CPackConfig.cmake" -B "$work/pkg" \
    >"$work/cpack.log" 2>&1; then
  cat "$work/cpack.log" >&2
  fail "cpack -G DEB failed"
fi
deb="$(ls "$work"/pkg/ceres-gait_*.deb)"
echo "built $(basename "$deb")"
version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' \
  "$build_dir/CPackConfig.cmake")"
[ -n "$version" ] || fail "no CPACK_PACKAGE_VERSION in CPackConfig.cmake"
field() { dpkg-deb --field "$deb" "$1"; }
[ "$(field Package)" = ceres-gait ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$version" ] || fail "Version: $(field Version)"
[ "$(field Maintainer)" = "The ceres_gait authors" ] ||
  fail "Maintainer: $(field Maintainer)"
depends="$(field Depends)"
for package in python3-matplotlib python3-numpy libgflags2.2 \
    libgoogle-glog0v6 libcholmod3 libstdc++6; do
  case ", $depends," in
    *", $package"[\ ,]*) ;;
    *) fail "Depends lacks $package: $depends" ;;
  esac
done
contents="$(dpkg-deb --contents "$deb" | awk '{print $NF}')"
for file in ./usr/bin/ceres_gait \
    ./usr/share/ceres_gait/scripts/report.py \
    ./usr/share/ceres_gait/scripts/result_files.py \
    ./usr/share/ceres_gait/problems/biped.json \
    ./usr/lib/libceres_gait.a \
    ./usr/lib/pkgconfig/ceres_gait.pc \
    ./usr/lib/cmake/ceres_gait/ceres_gaitConfig.cmake \
    ./usr/include/ceres_gait/ceres_gait.h \
    ./usr/include/ceres_gait/io/result_writer.h; do
  grep -qx -- "$file" <<<"$contents" || fail "the package lacks $file"
done

# An interpreter that records the script it runs, then runs it.
cat >"$work/python" <<EOF
#!/bin/sh
echo "\$1" >>"$work/scripts.log"
exec /usr/bin/python3 "\$@"
EOF
chmod +x "$work/python"

# run_installed PREFIX NAME: the installed tool under PREFIX solves, plots
# and reports into $work/NAME, running only the scripts under PREFIX.
run_installed() {
  local prefix="$1" out="$work/$2"
  local tool=(env -i PATH=/usr/bin:/bin HOME="$work" MPLCONFIGDIR="$work/mpl"
    CERES_GAIT_PYTHON="$work/python" "$prefix/bin/ceres_gait")
  : >"$work/scripts.log"
  "${tool[@]}" solve hopper_hop --output_dir="$out" >"$work/solve.log" 2>&1 ||
    { cat "$work/solve.log" >&2; fail "$prefix: solve hopper_hop failed"; }
  grep -q '"usable": *true' "$out/result.json" ||
    fail "$prefix: the hopper_hop result is not usable"
  "${tool[@]}" plot "$out" >"$work/plot.log" 2>&1 ||
    { cat "$work/plot.log" >&2; fail "$prefix: plot failed"; }
  [ -s "$out/trajectory.png" ] || fail "$prefix: plot wrote no trajectory.png"
  "${tool[@]}" report "$out" >"$work/report.log" 2>&1 ||
    { cat "$work/report.log" >&2; fail "$prefix: report failed"; }
  grep -q 'class="gait-animation"' "$out/report.html" ||
    fail "$prefix: report.html has no animation"
  [ "$(wc -l <"$work/scripts.log")" -eq 2 ] ||
    fail "$prefix: expected 2 scripts run, got $(cat "$work/scripts.log")"
  while read -r script; do
    case "$script" in
      "$prefix/share/ceres_gait/scripts/"*) ;;
      *) fail "$prefix: ran $script, not the installed script" ;;
    esac
  done <"$work/scripts.log"
  echo "$prefix/bin/ceres_gait: solve, plot and report ran"
}

# ---- 2. a fresh prefix -----------------------------------------------------
dpkg -x "$deb" "$work/root"
run_installed "$work/root/usr" extracted

# pkg-config: the flags of the extracted library build a program.
export PKG_CONFIG_PATH="$work/root/usr/lib/pkgconfig"
flags="$(pkg-config --cflags --libs ceres_gait)" ||
  fail "pkg-config does not find ceres_gait"
[ "$(pkg-config --modversion ceres_gait)" = "$version" ] ||
  fail "pkg-config version $(pkg-config --modversion ceres_gait)"
cat >"$work/names.cc" <<'EOF'
// Prints the built-in problems of the installed library.
#include <iostream>

#include "ceres_gait/transcription/builtin_problems.h"

int main() { std::cout << ceres_gait::BuiltinProblemNames() << "\n"; }
EOF
# shellcheck disable=SC2086  # the flags are words
c++ -O0 "$work/names.cc" -o "$work/names" $flags ||
  fail "cannot build with pkg-config --cflags --libs ceres_gait"
"$work/names" | grep -q hopper_hop || fail "the pkg-config program failed"
echo "pkg-config: built and ran a program against the package's library"

# ---- 3. dpkg -i and dpkg --purge --------------------------------------------
if [ "$(id -u)" -ne 0 ]; then
  echo "dpkg -i: skipped (not root)"
elif dpkg-query -W ceres-gait >/dev/null 2>&1 || [ -e /usr/bin/ceres_gait ]; then
  echo "dpkg -i: skipped (ceres-gait or /usr/bin/ceres_gait already here)"
else
  installed_by_test=1
  dpkg -i "$deb" >"$work/dpkg.log" 2>&1 ||
    { cat "$work/dpkg.log" >&2; fail "dpkg -i failed"; }
  run_installed /usr installed
  dpkg --purge ceres-gait >"$work/dpkg.log" 2>&1 ||
    { cat "$work/dpkg.log" >&2; fail "dpkg --purge failed"; }
  installed_by_test=0
  if [ -e /usr/bin/ceres_gait ] || [ -e /usr/share/ceres_gait ]; then
    fail "dpkg --purge left files behind"
  fi
  ! dpkg-query -W ceres-gait >/dev/null 2>&1 ||
    fail "dpkg --purge left the package registered"
  echo "dpkg -i, run, dpkg --purge: the machine is as it was"
fi
echo "run_deb_test: passed"
