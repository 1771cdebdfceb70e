#!/usr/bin/python3
"""Spatial sorting of the fibers (contacts/sortInterval, issue "paper-scale nozzle", item 4): the nozzle's
cost per step with the fibers in Morton order every N steps against never sorted, in one sitting, runs
alternating. Not a test: run on demand, results committed with the command that made them.

    dem/bench/runSortComparison.sh checkpoint CASE [steps (21)] [repeats (2)] [interval (50)]
    dem/bench/runSortComparison.sh seeded HEIGHT_MM [steps (20)] [repeats (2)] [interval (50)]
    dem/bench/runSortComparison.sh default ENDTIME_S [repeats (2)] [interval (50)]

checkpoint: continues a nozzle case from its dem/checkpoint (e.g. foam-cases/nozzlePaper after its run: the
            fibers in the order the inflow and the outflow left them) for `steps` steps, in copies under
            FNZ_BENCH_WORK (default /tmp/fnz-sort-comparison); CASE itself is not touched.
seeded:     the paper's fibers seeded at random in a barrel slab of the given height (dem/bench/nozzleScaling.py's
            scene, ~1.16e6 spheres per mm) on the default nozzle's flow, from t = 0.
default:    the default nozzle scene (foam-cases/nozzle, inflow on) from t = 0 to ENDTIME_S.
Both variants run the same binary (FNZ_BUILD, default the checkout's build) with `-threads` 2; the scene differs
in contacts/sortInterval only (0: never, against `interval`). Writes dem/bench/sortComparison.{csv,md}
(FNZ_BENCH_NAME: another name), every run and the medians.
"""
import csv
import os
import re
import shutil
import statistics
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
from nozzleScaling import PAPER_SCENE, Z_CONVERGENCE, prepare_flow  # noqa: E402


def with_interval(scene, interval):
    """The scene text with contacts/sortInterval set (the contacts dictionary must exist)."""
    scene = re.sub(r"\n\s*sortInterval\s+[0-9]+;", "", scene)
    out, n = re.subn(r"(\ncontacts\s*\{)", rf"\1 sortInterval {interval};", scene, count=1)
    if n != 1:
        sys.exit("runSortComparison.sh: error: the scene has no contacts dictionary")
    return out


def parse(text, timelog):
    row = {}
    m = re.search(r"done: (\d+) steps", text)
    first = re.search(r"continuing from .* after step (\d+) ", text)
    row["steps"] = int(m.group(1)) - (int(first.group(1)) if first else 0)
    m = re.search(r"profile of the steps \(([0-9.e+-]+) s\): neighbours ([0-9.e+-]+) s .*? flow\+drag ([0-9.e+-]+) s .*?"
                  r"motion ([0-9.e+-]+) s .*?; ([0-9.e+-]+) ns per sphere-step \((\d+) spheres", text)
    keys = ("stepSeconds", "neighbours", "flowDrag", "motion", "nsPerSphereStep", "spheres")
    for k, v in zip(keys, m.groups()):
        row[k] = float(v) if k != "spheres" else int(v)
    m = re.search(r"\(([0-9.e+-]+) constraint updates in ([0-9.e+-]+) s of this run\)", text)
    row["solverSeconds"] = float(m.group(2)) if m else 0.0
    m = re.search(r"spatial sorts of this process .*?: (\d+) changed the order, ([0-9.e+-]+) s", text)
    row["sorts"], row["sortSeconds"] = (int(m.group(1)), float(m.group(2))) if m else (0, 0.0)
    m = re.search(r"the DEM's arrays ([0-9.e+-]+) MB = [0-9.e+-]+ B per sphere at the end \(store ([0-9.e+-]+), engine "
                  r"([0-9.e+-]+), contact candidates ([0-9.e+-]+), contact law ([0-9.e+-]+)\)", text)
    row["arraysMB"], row["storeB"], row["engineB"], row["candidatesB"], row["lawB"] = (float(g) for g in m.groups())
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(timelog).read())
    row["peakRssMB"] = int(m.group(1)) / 1024.0
    return row


def checkpoint_time(path):
    """engine/time and engine/deltaT of a fiberDEM checkpoint (dem/engine/StateArchive.cpp: 8 bytes of magic,
    then blocks of u32 name length, name, u64 element size, u64 count, the bytes; a checksum at the end)."""
    found = {}
    with open(path, "rb") as f:
        f.seek(8)
        while len(found) < 2:
            head = f.read(4)
            if len(head) < 4:
                break
            length = struct.unpack("<I", head)[0]
            name = f.read(length).decode("latin-1")
            size, count = struct.unpack("<QQ", f.read(16))
            if name in ("engine/time", "engine/deltaT") and size * count == 8:
                found[name] = struct.unpack("<d", f.read(8))[0]
            else:
                f.seek(size * count, 1)
    if len(found) < 2:
        sys.exit(f"runSortComparison.sh: error: {path} holds no engine/time and engine/deltaT")
    return found["engine/time"], found["engine/deltaT"]


def checkpoint_case(source, case, scene, steps):
    """A copy of the nozzle case `source` that continues from its checkpoint with `scene` for `steps` steps."""
    os.makedirs(case)
    for entry in os.listdir(source):
        path = os.path.join(source, entry)
        if entry == "dem":
            os.makedirs(os.path.join(case, "dem"))
            for f in os.listdir(path):
                p = os.path.join(path, f)
                if f == "frames":  # written frames are read, never rewritten: links, not 2 GB of copies
                    shutil.copytree(p, os.path.join(case, "dem", f), copy_function=os.link)
                elif os.path.isfile(p):
                    shutil.copy2(p, os.path.join(case, "dem", f))
        elif os.path.isdir(path) and not entry.startswith("postProcessing"):
            shutil.copytree(path, os.path.join(case, entry), symlinks=True)
    # `steps` steps from the copied checkpoint (read from the copy: a running case may have written a newer one).
    t0, dt = checkpoint_time(os.path.join(case, "dem", "checkpoint"))
    scene = re.sub(r"endTime\s+[0-9.e+-]+;", f"endTime {t0 + (steps + 0.5) * dt:.9g};", scene, count=1)
    with open(os.path.join(case, "constant", "fiberCloudProperties"), "w") as f:
        f.write(scene)


def main():
    usage = ("usage: runSortComparison.sh checkpoint CASE [steps (21)] [repeats (2)] [interval (50)]\n"
             "       runSortComparison.sh seeded HEIGHT_MM [steps (20)] [repeats (2)] [interval (50)]\n"
             "       runSortComparison.sh default ENDTIME_S [repeats (2)] [interval (50)]")
    if len(sys.argv) < 4 or sys.argv[2] not in ("checkpoint", "seeded", "default"):
        sys.exit(usage)
    build, mode, what = sys.argv[1], sys.argv[2], sys.argv[3]
    rest = sys.argv[4:]
    if mode == "default":
        rest = [""] + rest  # no steps argument: the scene's own step to ENDTIME_S
    steps = int(rest[0]) if len(rest) > 0 and rest[0] else (21 if mode == "checkpoint" else 20)
    repeats = int(rest[1]) if len(rest) > 1 else 2
    interval = int(rest[2]) if len(rest) > 2 else 50
    work = os.environ.get("FNZ_BENCH_WORK", "/tmp/fnz-sort-comparison")
    os.makedirs(work, exist_ok=True)
    if mode == "checkpoint":
        source = os.path.abspath(what)
        ckpt = os.path.join(source, "dem", "checkpoint")
        if not os.path.isfile(ckpt):
            sys.exit(f"runSortComparison.sh: error: {ckpt} not found (run the case first)")
        scene = open(os.path.join(source, "constant", "fiberCloudProperties")).read()
        label = f"{os.path.basename(source)} from t = {checkpoint_time(ckpt)[0]:g} s"
    elif mode == "default":
        flow = prepare_flow(work)
        scene = open(os.path.join(ROOT, "foam-cases", "nozzle", "constant", "fiberCloudProperties")).read()
        scene = scene.replace("type        foam;", f'type        foam; case "{flow}";', 1)
        scene = re.sub(r"endTime +[0-9.e+-]+;", f"endTime {what};", scene, count=1)
        scene = re.sub(r"writeInterval +[0-9.e+-]+;", f"writeInterval {what};", scene, count=1)
        label = f"the default nozzle scene (inflow on) to t = {what} s"
    else:
        h = float(what)
        flow = prepare_flow(work)
        scene = PAPER_SCENE.format(flow=flow, lo=Z_CONVERGENCE, hi=Z_CONVERGENCE + h * 1e-3, end=f"{steps * 1.0e-4:.6g}")
        label = f"7 um fibers seeded in a {h:g} mm slab"
    rows = []
    for r in range(repeats):
        for sort in (0, interval):
            case = os.path.join(work, f"sort{sort}-{r}")
            shutil.rmtree(case, ignore_errors=True)
            text = with_interval(scene, sort)
            if mode == "checkpoint":
                checkpoint_case(source, case, text, steps)
            else:
                os.makedirs(os.path.join(case, "constant"))
                with open(os.path.join(case, "constant", "fiberCloudProperties"), "w") as f:
                    f.write(text)
            log, timelog = os.path.join(case, "log.bench"), os.path.join(case, "log.time")
            with open(log, "w") as out:
                subprocess.run(["/usr/bin/time", "-v", "-o", timelog, os.path.join(build, "bin", "fiberDEM"), "-case", case,
                                "-threads", "2"], stdout=out, stderr=subprocess.STDOUT, check=True)
            row = {"sortInterval": sort, "run": r, **parse(open(log).read(), timelog)}
            row["load"] = float(open("/proc/loadavg").read().split()[0])
            rows.append(row)
            print(row, flush=True)
            if mode == "checkpoint":  # ~1 GB per copy of the paper case: keep the logs only
                for entry in os.listdir(case):
                    if not entry.startswith("log."):
                        shutil.rmtree(os.path.join(case, entry), ignore_errors=True)
    keys = ["sortInterval", "run", "spheres", "steps", "stepSeconds", "nsPerSphereStep", "neighbours", "flowDrag", "motion",
            "solverSeconds", "sorts", "sortSeconds", "arraysMB", "storeB", "engineB", "candidatesB", "lawB", "peakRssMB", "load"]
    name = os.environ.get("FNZ_BENCH_NAME", "sortComparison")
    with open(os.path.join(HERE, name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows({k: r[k] for k in keys} for r in rows)
    med = {s: statistics.median(r["stepSeconds"] for r in rows if r["sortInterval"] == s) for s in (0, interval)}
    with open(os.path.join(HERE, name + ".md"), "w") as f:
        f.write(f"# Spatial sorting: {label}\n\n`dem/bench/runSortComparison.sh {' '.join(sys.argv[2:])}` (two threads, "
                f"{rows[0]['steps']} steps per run, runs alternating never sorted / sorted every {interval} steps).\n\n")
        f.write("| sortInterval | run | spheres | steps | steps' wall s | ns/sphere-step | neighbours s | flow+drag s | "
                "motion s | of it solver s | sorts | sort s | peak RSS MB | load after |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['sortInterval']} | {r['run']} | {r['spheres']} | {r['steps']} | {r['stepSeconds']:.2f} | "
                    f"{r['nsPerSphereStep']:.0f} | {r['neighbours']:.2f} | {r['flowDrag']:.2f} | {r['motion']:.2f} | "
                    f"{r['solverSeconds']:.2f} | {r['sorts']} | {r['sortSeconds']:.3f} | {r['peakRssMB']:.0f} | "
                    f"{r['load']:.2f} |\n")
        f.write(f"\nMedian wall time of the steps: never sorted {med[0]:.2f} s, sorted every {interval} steps "
                f"{med[interval]:.2f} s (sorted/never {med[interval] / med[0]:.2f}).\n")
    print(open(os.path.join(HERE, name + ".md")).read())


if __name__ == "__main__":
    main()
