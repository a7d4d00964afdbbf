#!/usr/bin/env python3
"""Print one table row per biped result directory (`ceres_gait solve biped`):

  speed  scheme  N  usable  gait  COT  double support  flight  humps
  stride time  starts (usable/total)  solve time [s] (median per start)

Reads RESULT_DIR/result.json of each directory given. Exit status 0, or 2
with a one-line message when a result is missing or malformed.

  gait_table.py RESULT_DIR [RESULT_DIR ...]
"""

import statistics
import sys
import os

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
_dont_write_bytecode = sys.dont_write_bytecode
sys.dont_write_bytecode = True
try:
    from result_files import InputError, is_number, load_result  # noqa: E402
finally:
    sys.dont_write_bytecode = _dont_write_bytecode


def number(value, digits=4):
    return f"{value:.{digits}f}" if is_number(value) else "-"


def row(directory):
    root, where = load_result(directory)
    try:
        gait = root["gait"]
        metrics = root["metrics"]
        speed = root["problem"]["half_stride"]["speed"]
    except (KeyError, TypeError):
        raise InputError(f"{where}: not a half-stride gait result") from None
    starts = root.get("starts", [])
    times = [s.get("time_s") for s in starts if is_number(s.get("time_s"))]
    usable = sum(1 for s in starts if s.get("usable") is True)
    humps = ",".join(str(s.get("humps")) for s in gait.get("stances", []))
    return (f"{speed:5.2f}  {root.get('scheme', '?'):17s} "
            f"{root.get('knots', '?'):>3}  "
            f"{'yes' if root.get('usable') is True else 'NO ':3s}  "
            f"{gait.get('label', '?'):15s} "
            f"{number(metrics.get('cost_of_transport')):>7s}  "
            f"{number(gait.get('double_support_fraction'), 3):>6s}  "
            f"{number(gait.get('flight_fraction'), 3):>6s}  "
            f"{humps:>5s}  {number(gait.get('stride_time'), 2):>6s}  "
            f"{usable}/{len(starts)}  "
            f"{number(statistics.median(times), 0) if times else '-':>6s}")


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    try:
        rows = [row(d) for d in argv]
    except InputError as e:
        print(f"gait_table.py: error: {' '.join(str(e).split())}",
              file=sys.stderr)
        return 2
    print("speed  scheme             N  use  gait            COT      "
          "DS      flight  humps  stride  starts  t/start[s]")
    for line in rows:
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
