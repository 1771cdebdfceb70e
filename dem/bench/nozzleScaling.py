#!/usr/bin/python3
"""Cost per step of the nozzle DEM from ~10,000 to ~1,000,000 spheres (issue "paper-scale nozzle", item 4): the
scaling table with fiberDEM's per-phase profile and the peak memory per sphere. Not a test: run on demand,
results committed with the command that made them.

    dem/bench/runNozzleScaling.sh [threads (2)] [steps (20)] [slab heights in mm (0.06 0.12 0.24 0.48)]

The flow is the default nozzle's (foam-cases/nozzle/Allrun -flowOnly in a copy). Rows:
  default    the default scene (30 um fibers, 8-sphere chains, seeded in the lowest 0.3 mm of the barrel)
  7um h=...  the paper's fibers (7 um, 8-sphere chains, aspect ratio 5.67, 11.58 %, hard contacts with the
             calibrated friction 1.08), seeded in a slab of height h above the convergence (no inflow): the
             sphere count grows with h, about 1.16e6 spheres per mm
Each case runs `steps` steps from its seeded state (the seeded barrel slab, before the fibers reach the cone;
the steady nozzle has more contacts) under /usr/bin/time -v. Columns: spheres, fibers, wall seconds of the
steps (fiberDEM's profile), per step, ns per sphere-step, the five phases' shares, the solver's time, peak
resident memory (bytes per sphere), and the projected wall time of the default endTime (1.2 s, ~12,000 steps).
Writes dem/bench/nozzleScaling.{csv,md,png}.
"""
import csv
import os
import re
import shutil
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
Z_CONVERGENCE = 1.856e-3  # m, the default nozzle's top of the cone (foam-cases/nozzle/system/nozzleDict)
FULL_STEPS = 11928        # the default scene's steps to endTime 1.2 s (postproc/results/nozzleDefault/Allrun.log)

PAPER_SCENE = """flow {{ type foam; case "{flow}"; }}
fluid {{ mu 1000; rho 0; }}
fibers {{ model rigid; layout chain; aspectRatio 5.67; diameter 7e-6; volumeFraction 0.1158; seeding random; seed 1;
         inflow off; region ({lo} {hi}); }}
time {{ endTime {end}; writeInterval {end}; deltaT auto; scheme midpoint; maxStrainPerStep 0.05; }}
physics {{ contacts on; walls on; lostTolerance 0; }}
contacts {{ model hard; friction 1.08; }}
checkpoint {{ wallInterval 0; }}
"""


def run(cmd, cwd, log):
    with open(log, "w") as out:
        return subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, check=False).returncode


def prepare_flow(work):
    flow = os.path.join(work, "flow")
    if os.path.isfile(os.path.join(flow, "log.simpleFoam")):
        return flow
    shutil.rmtree(flow, ignore_errors=True)
    shutil.copytree(os.path.join(ROOT, "foam-cases", "nozzle"), flow)
    env = dict(os.environ, FNZ_ROOT=ROOT)
    with open(os.path.join(work, "log.flow"), "w") as out:
        subprocess.run(["./Allrun", "-flowOnly"], cwd=flow, env=env, stdout=out, stderr=subprocess.STDOUT, check=True)
    return flow


def parse(log, timelog):
    text = open(log).read()
    row = {}
    m = re.search(r"scene: (\d+) rigid fibers .*?, (\d+) spheres", text)
    row["fibers"], row["spheres"] = int(m.group(1)), int(m.group(2))
    m = re.search(r"done: (\d+) steps of ([0-9.e+-]+) s", text)
    row["steps"], row["deltaT"] = int(m.group(1)), float(m.group(2))
    m = re.search(r"profile of the steps \(([0-9.e+-]+) s\): neighbours ([0-9.e+-]+) s .*? flow\+drag ([0-9.e+-]+) s .*?"
                  r"contact loads ([0-9.e+-]+) s .*? motion ([0-9.e+-]+) s .*? bookkeeping ([0-9.e+-]+) s", text)
    keys = ("stepSeconds", "neighbours", "flowDrag", "contactLoads", "motion", "bookkeeping")
    for k, v in zip(keys, m.groups()):
        row[k] = float(v)
    m = re.search(r"\(([0-9.e+-]+) constraint updates in ([0-9.e+-]+) s of this run\)", text)
    row["solverSeconds"] = float(m.group(2)) if m else 0.0
    m = re.search(r"(\d+) touching sphere pairs and (\d+) wall contacts", text)
    row["touchingPairs"], row["wallContacts"] = (int(m.group(1)), int(m.group(2))) if m else (0, 0)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(timelog).read())
    row["peakRssBytes"] = int(rss.group(1)) * 1024
    return row


def main():
    build, work, threads, steps = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    heights = [float(h) for h in sys.argv[5:]] or [0.06, 0.12, 0.24, 0.48]
    os.makedirs(work, exist_ok=True)
    flow = prepare_flow(work)
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    cases = [("default", None)] + [(f"7um h={h:g}mm", h) for h in heights]
    rows = []
    for label, h in cases:
        case = os.path.join(work, re.sub(r"[^A-Za-z0-9.]+", "_", label))
        shutil.rmtree(case, ignore_errors=True)
        os.makedirs(os.path.join(case, "constant"))
        if h is None:
            text = open(os.path.join(ROOT, "foam-cases", "nozzle", "constant", "fiberCloudProperties")).read()
            text = text.replace("type        foam;", f'type        foam; case "{flow}";', 1)
            text = re.sub(r"endTime\s+[0-9.e+-]+;", f"endTime {steps * 1.00604e-4:.6g};", text)
            text = re.sub(r"writeInterval\s+[0-9.e+-]+;", f"writeInterval {steps * 1.00604e-4:.6g};", text)
            text = text.replace("inflow          on;", "inflow          off;")
        else:
            end = f"{steps * 1.0e-4:.6g}"
            text = PAPER_SCENE.format(flow=flow, lo=Z_CONVERGENCE, hi=Z_CONVERGENCE + h * 1e-3, end=end)
        with open(os.path.join(case, "constant", "fiberCloudProperties"), "w") as f:
            f.write(text)
        log, timelog = os.path.join(case, "log.fiberDEM"), os.path.join(case, "log.time")
        print(f"nozzleScaling: {label} ...", flush=True)
        rc = run(["/usr/bin/time", "-v", "-o", timelog, os.path.join(build, "bin", "fiberDEM"), "-case", case,
                  "-threads", str(threads)], case, log)
        if rc != 0:
            print(f"nozzleScaling: {label} failed (exit {rc}), see {log}", file=sys.stderr)
            continue
        row = dict(case=label, threads=threads, loadAverage=load, **parse(log, timelog))
        per = row["stepSeconds"] / row["steps"]
        row["secondsPerStep"] = per
        row["nsPerSphereStep"] = 1e9 * per / row["spheres"]
        row["bytesPerSphere"] = row["peakRssBytes"] / row["spheres"]
        row["projectedHours"] = per * FULL_STEPS / 3600.0
        rows.append(row)
        print(f"nozzleScaling: {label}: {row['spheres']} spheres, {per:.4g} s per step, "
              f"{row['nsPerSphereStep']:.4g} ns per sphere-step, {row['bytesPerSphere']:.0f} B per sphere (peak RSS)",
              flush=True)
    if not rows:
        sys.exit("nozzleScaling: no case ran")
    fields = ["case", "spheres", "fibers", "threads", "steps", "deltaT", "stepSeconds", "secondsPerStep", "nsPerSphereStep",
              "neighbours", "flowDrag", "contactLoads", "motion", "bookkeeping", "solverSeconds", "touchingPairs",
              "wallContacts", "peakRssBytes", "bytesPerSphere", "projectedHours", "loadAverage"]
    with open(os.path.join(HERE, "nozzleScaling.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in fields})
    with open(os.path.join(HERE, "nozzleScaling.md"), "w") as f:
        f.write("# Nozzle DEM cost per step against sphere count\n\n")
        f.write(f"`dem/bench/runNozzleScaling.sh {threads} {steps} {' '.join(f'{h:g}' for h in heights)}` "
                f"({threads} threads, {steps} steps from the seeded state, load average {load} at the start).\n\n")
        f.write("| case | spheres | s/step | ns/sphere-step | neighbours | flow+drag | motion | of it solver | "
                "bookkeeping | peak RSS B/sphere | projected h for 12k steps |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            t = r["stepSeconds"]
            f.write(f"| {r['case']} | {r['spheres']} | {r['secondsPerStep']:.3g} | {r['nsPerSphereStep']:.3g} | "
                    f"{100 * r['neighbours'] / t:.0f} % | {100 * r['flowDrag'] / t:.0f} % | {100 * r['motion'] / t:.0f} % | "
                    f"{100 * r['solverSeconds'] / t:.0f} % | {100 * r['bookkeeping'] / t:.0f} % | {r['bytesPerSphere']:.0f} | "
                    f"{r['projectedHours']:.2f} |\n")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    n = [r["spheres"] for r in rows]
    ax[0].loglog(n, [r["secondsPerStep"] for r in rows], "o-")
    ax[0].set_xlabel("spheres")
    ax[0].set_ylabel("wall s per step")
    ax[0].set_title("cost per step")
    ax[1].semilogx(n, [r["nsPerSphereStep"] for r in rows], "o-", label="ns per sphere-step")
    ax[1].semilogx(n, [r["bytesPerSphere"] for r in rows], "s--", label="peak RSS bytes per sphere")
    ax[1].set_xlabel("spheres")
    ax[1].legend()
    ax[1].set_title("per sphere")
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "nozzleScaling.png"), dpi=120)


if __name__ == "__main__":
    main()
