#!/usr/bin/python3
"""Two fiberDEM builds on the default nozzle scene with its inflow, from t = 0 to a given time: neighbour-list
builds and additions, wall time of the steps and the per-phase profile (dem/bench/RESULTS.md, "Contact lists
across entries and exits"). Not a test: run on demand, results committed with the command that made them.

    dem/bench/runListComparison.sh BASE_BUILD NEW_BUILD [endTime s (0.35)] [repeats (2)]

BASE_BUILD, NEW_BUILD: build directories with bin/fiberDEM (e.g. one of a `git worktree` at the older
revision). The runs alternate (base, new, base, new, ...) on one thread, so that both see the same load;
the table gives every run and the medians. The flow is the default nozzle's (foam-cases/nozzle/Allrun
-flowOnly in a copy under FNZ_BENCH_WORK, default /tmp/fnz-list-comparison; reused when present).
Writes dem/bench/NAME.{csv,md}, NAME from FNZ_BENCH_NAME (default listComparison), with the summary's
list builds by cause where the builds print them (since 2026-12-21; empty otherwise).
"""
import csv
import os
import re
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
from nozzleScaling import prepare_flow  # noqa: E402


def parse(text):
    row = {}
    m = re.search(r"done: (\d+) steps", text)
    row["steps"] = int(m.group(1))
    m = re.search(r"profile of the steps \(([0-9.e+-]+) s\): neighbours ([0-9.e+-]+) s .*? flow\+drag ([0-9.e+-]+) s .*?"
                  r"motion ([0-9.e+-]+) s", text)
    row["stepSeconds"], row["neighbours"], row["flowDrag"], row["motion"] = (float(g) for g in m.groups())
    m = re.search(r"contacts: (\d+) neighbour-list builds(?: \(and (\d+) additions)?", text)
    row["builds"], row["additions"] = int(m.group(1)), int(m.group(2) or 0)
    m = re.search(r"inserted (\d+) = inside (\d+) \+ exited (\d+) \+ lost (\d+) \(", text)
    row["inserted"], row["exited"] = int(m.group(1)), int(m.group(3))
    m = re.search(r"list builds of this process by cause: (\d+) the flow's strain, (\d+) motion relative to the flow, "
                  r"(\d+) near the mesh wall", text)
    row["byStrain"], row["byMotion"], row["byWall"] = (int(g) for g in m.groups()) if m else ("", "", "")
    return row


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: runListComparison.sh BASE_BUILD NEW_BUILD [endTime (0.35)] [repeats (2)]")
    builds = {"base": sys.argv[1], "new": sys.argv[2]}
    end = float(sys.argv[3]) if len(sys.argv) > 3 else 0.35
    repeats = int(sys.argv[4]) if len(sys.argv) > 4 else 2
    for name, b in builds.items():
        if not os.access(os.path.join(b, "bin", "fiberDEM"), os.X_OK):
            sys.exit(f"runListComparison.sh: error: {b}/bin/fiberDEM not found ({name} build)")
    work = os.environ.get("FNZ_BENCH_WORK", "/tmp/fnz-list-comparison")
    os.makedirs(work, exist_ok=True)
    flow = prepare_flow(work)
    scene = open(os.path.join(ROOT, "foam-cases", "nozzle", "constant", "fiberCloudProperties")).read()
    scene = scene.replace("type        foam;", f'type        foam; case "{flow}";', 1)
    scene = re.sub(r"endTime +[0-9.e+-]+;", f"endTime {end};", scene, count=1)
    scene = re.sub(r"writeInterval +[0-9.e+-]+;", f"writeInterval {end};", scene, count=1)
    rows = []
    for r in range(repeats):
        for name, b in builds.items():
            case = os.path.join(work, f"{name}-{r}")
            shutil.rmtree(case, ignore_errors=True)
            os.makedirs(os.path.join(case, "constant"))
            with open(os.path.join(case, "constant", "fiberCloudProperties"), "w") as f:
                f.write(scene)
            with open(os.path.join(case, "log.fiberDEM"), "w") as out:
                subprocess.run([os.path.join(b, "bin", "fiberDEM"), "-case", case, "-threads", "1"], stdout=out,
                               stderr=subprocess.STDOUT, check=True)
            row = {"build": name, "run": r, **parse(open(os.path.join(case, "log.fiberDEM")).read())}
            load = open("/proc/loadavg").read().split()[0]
            row["load"] = float(load)
            rows.append(row)
            print(row, flush=True)
    keys = ["build", "run", "steps", "builds", "byStrain", "byMotion", "byWall", "additions", "inserted", "exited",
            "stepSeconds", "neighbours", "flowDrag", "motion", "load"]
    name = os.environ.get("FNZ_BENCH_NAME", "listComparison")
    with open(os.path.join(HERE, name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    med = {n: statistics.median(r["stepSeconds"] for r in rows if r["build"] == n) for n in builds}
    with open(os.path.join(HERE, name + ".md"), "w") as f:
        f.write(f"Default nozzle scene (inflow on) to t = {end} s, one thread, runs alternating base/new "
                f"(`dem/bench/runListComparison.sh {' '.join(sys.argv[1:])}`).\n\n")
        f.write("| build | run | steps | list builds | by strain / motion / wall | additions | inserted | exited | "
                "steps' wall s | neighbours s | flow+drag s | motion s | load after |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['build']} | {r['run']} | {r['steps']} | {r['builds']} | {r['byStrain']} / {r['byMotion']} / "
                    f"{r['byWall']} | {r['additions']} | {r['inserted']} | "
                    f"{r['exited']} | {r['stepSeconds']:.1f} | {r['neighbours']:.2f} | {r['flowDrag']:.1f} | "
                    f"{r['motion']:.1f} | {r['load']:.1f} |\n")
        f.write(f"\nMedian wall time of the steps: base {med['base']:.1f} s, new {med['new']:.1f} s "
                f"(new/base {med['new'] / med['base']:.2f}).\n")
    print(open(os.path.join(HERE, name + ".md")).read())


if __name__ == "__main__":
    main()
