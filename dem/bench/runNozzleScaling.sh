#!/bin/bash
# Cost per step of the nozzle DEM against sphere count, with the per-phase profile and peak memory per sphere
# (dem/bench/RESULTS.md, "Nozzle scaling"). Writes dem/bench/nozzleScaling.{csv,md,png}.
# Usage: dem/bench/runNozzleScaling.sh [threads (2)] [steps (20)] [slab heights in mm (0.06 0.12 0.24 0.48)]
# Environment: FNZ_BUILD (build dir with fiberDEM, default: build of the checkout), FNZ_BENCH_WORK (cases,
#              default /tmp/fnz-nozzle-scaling).
set -e
here="$(cd "$(dirname "$0")" && pwd)"
build="${FNZ_BUILD:-$here/../../build}"
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
[ -x "$build/bin/fiberDEM" ] || { echo "runNozzleScaling.sh: error: $build/bin/fiberDEM not found (cmake --build $build --target fiberDEM)" >&2; exit 1; }
threads="${1:-2}"; steps="${2:-20}"; shift 2 || shift $#
exec /usr/bin/python3 "$here/nozzleScaling.py" "$build" "${FNZ_BENCH_WORK:-/tmp/fnz-nozzle-scaling}" "$threads" "$steps" "$@"
