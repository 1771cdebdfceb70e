#!/bin/bash
# Side-by-side throughput of fiberDEM and the LAMMPS peer (shared/bench/lammps-fiber-shear) on the
# same scene (96,000 spheres of 2,000 bonded hexagon fibers at 10 %, Hertz-Mindlin, truss bonds, Stokes
# drag toward simple shear, dt = 4e-9 s), in one sitting: repetitions interleaved (LAMMPS, ours, LAMMPS,
# ours, ...) at 1 and 2 threads (LAMMPS: MPI ranks, ours: OpenMP threads), median of the repetitions.
# Throughput per core two ways: sphere-steps per wall second divided by the threads, and sphere-steps per
# CPU second (user + system time of the timed loop: LAMMPS's "% CPU use" x ranks x loop time, ours from
# getrusage), which stays meaningful when other work shares the cores. Not niced (short timing runs).
# Writes dem/bench/peerBenchmark.csv (every run); plotPeerBenchmark.py makes peerBenchmark.md and .png.
# FNZ_PEER_BASELINE=/path/to/demPeerBench (an older build) adds its runs as code fiberDEM-baseline, right
# before ours in every repetition, for speed-ups measured in the same sitting.
# Usage: dem/bench/runPeerBenchmark.sh [build dir] [repetitions] [steps] [warm-up steps]
#        (defaults: build, 3, 2000, 200; needs the demPeerBench target and lmp on PATH)
set -e
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:-$here/../../build}" && pwd)"
reps="${2:-3}"; steps="${3:-2000}"; warm="${4:-200}"
kit="${FNZ_PEER_KIT:-/work/shared/bench/lammps-fiber-shear}"
work="${FNZ_BENCH_WORK:-/tmp/fnz-peer-bench}"
mkdir -p "$work"
data="$work/fibers_100k.data"
if [ ! -s "$data" ]; then
    /usr/bin/python3 "$kit/gen_fibers.py" 2000 80 80 78.5 "$data" 12345
fi
out="$here/peerBenchmark.csv"
echo "code,threads,repetition,spheres,steps,seconds,cpuSeconds,sphereStepsPerSecond,sphereStepsPerSecondPerCore,sphereStepsPerCpuSecond,load1" > "$out"
load() { cut -d' ' -f1 /proc/loadavg; }
for rep in $(seq 1 "$reps"); do
    for threads in 1 2; do
        l=$(load)
        (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$threads" lmp -in "$kit/in.fibers_shear.lmp" \
            -var data "$data" -var nsteps "$steps" -var nwarm "$warm" -log "log.lammps.$threads.$rep" -screen none)
        log="$work/log.lammps.$threads.$rep"
        t=$(grep '^Loop time' "$log" | tail -n 1 | awk '{print $4}')
        atoms=$(grep '^Loop time' "$log" | tail -n 1 | awk '{print $(NF-1)}')
        pct=$(grep 'CPU use with' "$log" | tail -n 1 | awk '{sub("%", "", $1); print $1}')
        awk -v n="$atoms" -v s="$steps" -v t="$t" -v c="$threads" -v p="$pct" -v rep="$rep" -v l="$l" \
            'BEGIN{cpu = t * c * p / 100; printf "lammps,%d,%d,%d,%d,%s,%.4f,%.5g,%.5g,%.5g,%s\n", c, rep, n, s, t, cpu, n*s/t, n*s/t/c, n*s/cpu, l}' | tee -a "$out"
        codes="fiberDEM"
        [ -n "$FNZ_PEER_BASELINE" ] && codes="fiberDEM-baseline fiberDEM"
        for code in $codes; do
            bin="$build/bin/demPeerBench"
            [ "$code" = fiberDEM-baseline ] && bin="$FNZ_PEER_BASELINE"
            l=$(load)
            row=$(cd "$here/../.." && OMP_NUM_THREADS=$threads "$bin" dem/bench/peerScene "$steps" "$warm")
            echo "$row" > "$work/$code.$threads.$rep.csv"
            echo "$row" | awk -F, -v code="$code" -v rep="$rep" -v l="$l" \
                '{printf "%s,%d,%d,%d,%d,%s,%s,%.5g,%.5g,%.5g,%s\n", code, $1, rep, $2, $3, $4, $8, $5, $5/$1, $2*$3/$8, l}' | tee -a "$out"
        done
    done
done
/usr/bin/python3 "$here/plotPeerBenchmark.py" "$out"
