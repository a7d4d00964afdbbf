# shellcheck shell=bash disable=SC2034  # sets variables for its caller
# Shared by scripts/parallel_sweep.sh and scripts/slurm_sweep.sh (sourced):
# their command line
#   [-n SHARDS] [-o OUT_DIR] [-t TOOL] [-X VALUE] [--] PROBLEM [SWEEP_FLAGS...]
# the programs they need and the list of their shards' part files.

# Prints the header comment of SCRIPT (from "# A sharded" to "set -euo") on
# stderr and exits 2.
sweep_usage() {
  sed -n '/^# A sharded/,/^set -euo/p' "$1" |
    sed -e '/^set -euo/d' -e 's/^# \{0,1\}//' >&2
  exit 2
}

# parse_sweep_arguments SCRIPT LETTER ARGS...: sets shards (default: its
# value before the call), out_dir (default out/<PROBLEM>_sweep), tool
# (default ceres_gait), extra (the value of -LETTER, if given), problem and
# the array sweep_flags; a usage error exits 2.
parse_sweep_arguments() {
  local script="$1" letter="$2" option OPTIND=1
  shift 2
  out_dir=""
  tool="ceres_gait"
  while getopts "n:o:t:${letter}:h" option; do
    case "$option" in
      n) shards="$OPTARG" ;;
      o) out_dir="$OPTARG" ;;
      t) tool="$OPTARG" ;;
      "$letter") extra="$OPTARG" ;;
      *) sweep_usage "$script" ;;
    esac
  done
  shift $((OPTIND - 1))
  [ "${1:-}" = "--" ] && shift
  [ $# -ge 1 ] || sweep_usage "$script"
  problem="$1"
  shift
  sweep_flags=("$@")
  case "$shards" in
    '' | *[!0-9]* | 0)
      echo "$(basename "$script"): -n $shards: not a positive number" >&2
      exit 2
      ;;
  esac
  out_dir="${out_dir:-out/${problem}_sweep}"
}

# sweep_parts OUT_DIR SHARDS: sets the array parts to the shards' part files
# OUT_DIR/sweep_shard<I>of<SHARDS>.json, I = 1..SHARDS.
sweep_parts() {
  local i
  parts=()
  for ((i = 1; i <= $2; ++i)); do
    parts+=("$1/sweep_shard${i}of$2.json")
  done
}

# require_program SCRIPT PROGRAM HINT: exits 2 with a one-line message when
# PROGRAM is not on the PATH.
require_program() {
  command -v "$2" >/dev/null 2>&1 || {
    echo "$(basename "$1"): $2 not found ($3)" >&2
    exit 2
  }
}
