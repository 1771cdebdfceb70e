#!/bin/bash
# Two fiberDEM builds on the default nozzle scene (inflow on): list builds, additions, wall time, profile
# (dem/bench/RESULTS.md, "Contact lists across entries and exits"). Writes dem/bench/listComparison.{csv,md}
# (FNZ_BENCH_NAME: another name).
# Usage: dem/bench/runListComparison.sh BASE_BUILD NEW_BUILD [endTime s (0.35)] [repeats (2)]
# Environment: FNZ_BENCH_WORK (cases, default /tmp/fnz-list-comparison), FNZ_BENCH_NAME (output name).
set -e
here="$(cd "$(dirname "$0")" && pwd)"
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
exec /usr/bin/python3 "$here/listComparison.py" "$@"
