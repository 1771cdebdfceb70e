#!/bin/bash
# Spatial sorting (contacts/sortInterval) against none on the nozzle: cost per step, runs alternating
# (dem/bench/RESULTS.md, "Spatial sorting"). Writes dem/bench/sortComparison.{csv,md} (FNZ_BENCH_NAME: another name).
# Usage: dem/bench/runSortComparison.sh checkpoint CASE [steps (21)] [repeats (2)] [interval (50)]
#        dem/bench/runSortComparison.sh seeded HEIGHT_MM [steps (20)] [repeats (2)] [interval (50)]
# Environment: FNZ_BUILD (build dir with fiberDEM, default: build of the checkout), FNZ_BENCH_WORK (cases,
#              default /tmp/fnz-sort-comparison), FNZ_BENCH_NAME (output name).
set -e
here="$(cd "$(dirname "$0")" && pwd)"
build="${FNZ_BUILD:-$here/../../build}"
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
[ -x "$build/bin/fiberDEM" ] || { echo "runSortComparison.sh: error: $build/bin/fiberDEM not found (cmake --build $build --target fiberDEM)" >&2; exit 1; }
exec /usr/bin/python3 "$here/sortComparison.py" "$build" "$@"
