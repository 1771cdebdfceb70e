#!/bin/bash
# Cost of a hard-contact nozzle step with contacts, one binary against another (dem/bench/RESULTS.md, "Rigid
# motion and the hard law's constraints"): the paper's 7 um fibers seeded in a 0.12 mm barrel slab above the
# default nozzle's convergence (139,336 spheres, as runNozzleScaling.sh's h=0.12mm row) are run to t = 0.08 s with
# the first build, where ~1,700 sphere pairs touch; each build then continues that state (a copy) for
#   - callgrind: 4 steps on one thread, instructions of Engine::step only (repeatable whatever the load), and
#   - wall time: 30 steps on 2 threads, the builds alternating, `repeats` times (fiberDEM's step profile).
# Usage: dem/bench/runMotionCost.sh BUILD_DIR [BUILD_DIR ...]   (each with bin/fiberDEM; the first makes the state)
# Environment: FNZ_BENCH_WORK (default /tmp/fnz-motion-cost), FNZ_REPEATS (3).
set -e
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
[ $# -ge 1 ] || { echo "usage: $0 BUILD_DIR [BUILD_DIR ...]" >&2; exit 1; }
for b in "$@"; do
    [ -x "$b/bin/fiberDEM" ] || { echo "runMotionCost.sh: error: $b/bin/fiberDEM not found" >&2; exit 1; }
done
command -v valgrind > /dev/null || { echo "runMotionCost.sh: error: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
work="${FNZ_BENCH_WORK:-/tmp/fnz-motion-cost}"
repeats="${FNZ_REPEATS:-3}"
mkdir -p "$work"
dt=0.000100629 # the scene's step (deltaT auto: 0.05 strain on the default flow)

# The flow: the default nozzle's (as runNozzleScaling.sh).
if [ ! -f "$work/flow/log.simpleFoam" ]; then
    rm -rf "$work/flow"
    cp -r "$root/foam-cases/nozzle" "$work/flow"
    (cd "$work/flow" && FNZ_ROOT="$root" ./Allrun -flowOnly > "$work/log.flow" 2>&1)
fi
scene() { # endTime
    cat <<EOF
flow { type foam; case "$work/flow"; }
fluid { mu 1000; rho 0; }
fibers { model rigid; layout chain; aspectRatio 5.67; diameter 7e-6; volumeFraction 0.1158; seeding random; seed 1;
         inflow off; region (1.856e-3 1.976e-3); }
time { endTime $1; writeInterval $1; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }
physics { contacts on; walls on; lostTolerance 0; }
contacts { model hard; friction 1.08; }
checkpoint { wallInterval 0; }
EOF
}
# The state at t = 0.08 s, made once by the first build.
if [ ! -f "$work/state/dem/checkpoint" ]; then
    rm -rf "$work/state"
    mkdir -p "$work/state/constant"
    scene 0.08 > "$work/state/constant/fiberCloudProperties"
    echo "runMotionCost: seeding and running the slab to t = 0.08 s with $1 ..."
    (cd "$work/state" && "$1/bin/fiberDEM" -case . -threads 2 > log.fiberDEM 2>&1)
fi
grep -o "[0-9]* touching sphere pairs" "$work/state/log.fiberDEM" | tail -1

# A copy of the state continued by `steps` steps.
copyState() { # name steps
    rm -rf "$work/$1"
    cp -r "$work/state" "$work/$1"
    rm -f "$work/$1/log.fiberDEM"
    scene "$(/usr/bin/python3 -c "print(0.08 + $2 * $dt)")" > "$work/$1/constant/fiberCloudProperties"
}
echo "runMotionCost: callgrind, 4 steps, one thread (instructions of Engine::step)"
n=0
for b in "$@"; do
    n=$((n + 1))
    copyState "cg$n" 4
    (cd "$work/cg$n" && OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file=cg.out \
        "--toggle-collect=fnz::dem::Engine::step()" "$b/bin/fiberDEM" -case . -threads 1 > log.fiberDEM 2> log.valgrind)
    echo "  $b: $(grep -o 'Collected : [0-9]*' "$work/cg$n/log.valgrind")"
done
echo "runMotionCost: wall time of 30 steps at 2 threads, alternating ($repeats rounds)"
for r in $(seq "$repeats"); do
    n=0
    for b in "$@"; do
        n=$((n + 1))
        copyState "wall$n" 30
        (cd "$work/wall$n" && OMP_WAIT_POLICY=passive "$b/bin/fiberDEM" -case . -threads 2 > log.fiberDEM 2>&1)
        echo "  round $r $b: $(grep -o 'profile of the steps ([0-9.e+-]* s)' "$work/wall$n/log.fiberDEM"); $(grep -o 'the DEM.s arrays.*' "$work/wall$n/log.fiberDEM")"
    done
done
