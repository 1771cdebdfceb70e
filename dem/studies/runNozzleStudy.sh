#!/bin/bash
# Error against run time of the nozzle's outlet A_zz: the default nozzle scene (foam-cases/nozzle) along three
# axes, each varied alone around the default (time/safety 0.2, time/endTime 1.2 s, mesh 10 x 6):
#   dt:          time/safety (the default scene's step is set by the contacts, safety x their stability bound);
#   fiber count: time/endTime, the run length, i.e. the number of outlet exits the steady-state estimate is
#                based on (the inflow volume fraction would change the suspension, not just the sample size);
#   mesh:        the nozzle mesh's mesh/coreCells and mesh/radialCells (nozzleDict), each resolution with its own
#                converged flow (a copy of the case run with Allrun -flowOnly, cached under the work dir).
# Each point: fiberDEM on a copy of its flow, fiberPost's outlet A_zz +- SE, the DEM's wall and CPU time, the
# flow's cell count; rows go to nozzleStudy.csv here (a rerun point replaces its row), then the plot script
# writes nozzleStudy.{md,png}.
# Usage: dem/studies/runNozzleStudy.sh [bin dir] [points...]
#   bin dir: where fiberDEM, fiberPost and the flow tools are (default build/bin); points: names of the table
#   below (default all). Work dir ${FNZ_STUDY_DIR:-/tmp/fnz-nozzle-study}: flow-c<core>r<radial>/ per mesh,
#   <point>/ per point. Two invocations with different points may run side by side (the CSV is locked) once
#   their flows exist: FNZ_STUDY_FLOWS_ONLY=1 makes the flows of the given points and stops.
set -e
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$(cd "${1:-$root/build/bin}" && pwd)"
shift || true
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
export PATH="$bin:$PATH"
work="${FNZ_STUDY_DIR:-/tmp/fnz-nozzle-study}"
case="$root/foam-cases/nozzle"

# name safety endTime coreCells radialCells
points="s0.4 0.4 1.2 10 6
s0.2 0.2 1.2 10 6
s0.1 0.1 1.2 10 6
T0.8 0.2 0.8 10 6
T2 0.2 2 10 6
m6 0.2 1.2 6 4
m14 0.2 1.2 14 8"
if [ "$#" -gt 0 ]; then
    points="$(echo "$points" | grep -E "^($(echo "$@" | tr ' ' '|')) ")" ||
        { echo "runNozzleStudy: error: no point named $* (expected some of: $(echo "$points" | cut -d' ' -f1 | tr '\n' ' '))" >&2; exit 1; }
fi

csv="$here/nozzleStudy.csv"
header="point,safety,endTime,deltaT,steps,exits,Azz,AzzSE,demWallSeconds,demCpuSeconds,windowExits,coreCells,radialCells,cells,streamlineAzz,flowWallSeconds"
oldHeader="point,safety,endTime,deltaT,steps,exits,Azz,AzzSE,demWallSeconds,demCpuSeconds"

# flowCase CORE RADIAL: the converged flow of the nozzle case at that mesh resolution (made once, then reused)
flowCase()
{
    local dir="$work/flow-c$1r$2"
    if [ ! -f "$dir/done" ]; then
        rm -rf "$dir" && mkdir -p "$dir"
        cp -r "$case/0.orig" "$case/constant" "$case/system" "$case/Allrun" "$case/Allclean" "$dir/"
        (cd "$dir" && FNZ_ROOT="$root" FNZ_BIN="$bin" ./Allclean)
        foamDictionary -entry mesh/coreCells -set "$1" "$dir/system/nozzleDict" > /dev/null
        foamDictionary -entry mesh/radialCells -set "$2" "$dir/system/nozzleDict" > /dev/null
        echo "runNozzleStudy: flow at mesh $1 x $2 in $dir" >&2
        (cd "$dir" && FNZ_ROOT="$root" FNZ_BIN="$bin" /usr/bin/time -f "%e" -o flowTime.txt ./Allrun -flowOnly > log.Allrun 2>&1) ||
            { echo "runNozzleStudy: error: the flow at mesh $1 x $2 failed: $dir/log.Allrun" >&2; tail -n 5 "$dir/log.Allrun" >&2; return 1; }
        touch "$dir/done"
    fi
    echo "$dir"
}

# addRow NAME LINE: replace NAME's row of the CSV by LINE (an older-format file keeps its rows, padded)
addRow()
{
    (
        flock 9
        if [ ! -f "$csv" ]; then
            echo "$header" > "$csv"
        elif [ "$(head -1 "$csv")" = "$oldHeader" ]; then
            { echo "$header"; tail -n +2 "$csv" | sed 's/$/,,,,,,/'; } > "$csv.tmp" && mv "$csv.tmp" "$csv"
        fi
        { head -1 "$csv"; tail -n +2 "$csv" | grep -v "^$1,"; echo "$2"; } > "$csv.tmp" && mv "$csv.tmp" "$csv"
    ) 9> "$work/nozzleStudy.csv.lock"
}

mkdir -p "$work"
echo "$points" | while read -r name safety endTime core radial; do
    flow="$(flowCase "$core" "$radial")"
    [ -z "${FNZ_STUDY_FLOWS_ONLY:-}" ] || continue
    dir="$work/$name"
    rm -rf "$dir" && mkdir -p "$dir"
    latest="$(foamListTimes -case "$flow" -latestTime -noZero 2> /dev/null | tail -1)"
    cp -r "$flow/constant" "$flow/system" "$flow/$latest" "$dir/"
    foamDictionary -entry time/safety -set "$safety" "$dir/constant/fiberCloudProperties" > /dev/null
    foamDictionary -entry time/endTime -set "$endTime" "$dir/constant/fiberCloudProperties" > /dev/null
    echo "runNozzleStudy: $name (safety $safety, endTime $endTime, mesh $core x $radial) started $(date +%T), $(uptime | sed 's/.*load/load/')"
    /usr/bin/time -f "%e %U %S" -o "$dir/time.txt" fiberDEM -case "$dir" > "$dir/log.fiberDEM" 2>&1 ||
        { echo "runNozzleStudy: error: fiberDEM failed on $name: $dir/log.fiberDEM" >&2; tail -n 3 "$dir/log.fiberDEM" >&2; exit 1; }
    fiberPost -case "$dir" > "$dir/log.fiberPost" 2>&1 ||
        { echo "runNozzleStudy: error: fiberPost failed on $name: $dir/log.fiberPost" >&2; tail -n 3 "$dir/log.fiberPost" >&2; exit 1; }
    read -r wall user sys < "$dir/time.txt"
    # fiberPost: outlet A_zz = 0.7245 +- 0.008819 (DEM, 739 exits from t = 0.7319 s (MSER), ...)
    line="$(grep -m1 "outlet A_zz = .* (DEM" "$dir/log.fiberPost")"
    azz="$(echo "$line" | sed -E 's/.*A_zz = ([^ ]+) \+- ([^ ]+).*/\1/')"
    se="$(echo "$line" | sed -E 's/.*A_zz = ([^ ]+) \+- ([^ ]+).*/\2/')"
    window="$(echo "$line" | sed -E 's/.*\(DEM, ([0-9]+) exits.*/\1/')"
    dt="$(grep -m1 "deltaT " "$dir/dem/effectiveProperties" | awk '{print $2}' | tr -d ';')"
    steps="$(grep -m1 " steps " "$dir/dem/effectiveProperties" | awk '{print $2}' | tr -d ';')"
    exits=$(($(wc -l < "$dir/dem/exits.csv") - 1))
    cells="$(awk '/^ *cells:/ {print $2; exit}' "$flow/log.checkMesh")"
    ft="$(grep -m1 "outlet A_zz = " "$flow/log.fiberPost.streamlineFT" | sed -E 's/.*A_zz = ([^ ]+) .*/\1/')"
    addRow "$name" "$name,$safety,$endTime,$dt,$steps,$exits,$azz,$se,$wall,$(echo "$user + $sys" | bc),$window,$core,$radial,$cells,$ft,$(cat "$flow/flowTime.txt")"
    echo "runNozzleStudy: $name: A_zz $azz +- $se ($window exits), DEM $wall s wall, $(echo "$user + $sys" | bc) s CPU"
done
[ -z "${FNZ_STUDY_FLOWS_ONLY:-}" ] || { echo "runNozzleStudy: flows in $work"; exit 0; }
/usr/bin/python3 "$here/plotNozzleStudy.py" "$csv"
echo "wrote $here/nozzleStudy.csv, .md, .png"
