#!/usr/bin/python3
"""Medians of dem/bench/peerBenchmark.csv (runPeerBenchmark.sh): sphere-steps/s per core of fiberDEM and
LAMMPS (and of an older fiberDEM build, fiberDEM-baseline, when the run had one) at 1 and 2 threads (per
wall second / threads, and per CPU second), the ratios fiberDEM / LAMMPS and fiberDEM / baseline and each
code's 2-core speed-up; writes peerBenchmark.md and peerBenchmark.png next to the CSV."""
import csv
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

path = sys.argv[1]
rows = list(csv.DictReader(open(path)))
codes = [c for c in ("lammps", "fiberDEM-baseline", "fiberDEM") if any(r["code"] == c for r in rows)]
metrics = {"wall": "sphereStepsPerSecondPerCore", "cpu": "sphereStepsPerCpuSecond"}


def values(code, threads, key):
    return [float(r[key]) for r in rows if r["code"] == code and int(r["threads"]) == threads]


def median(code, threads, key):
    v = values(code, threads, key)
    return statistics.median(v) if v else None


base = os.path.splitext(path)[0]
with open(base + ".md", "w") as f:
    f.write("| code | threads | runs | median sphere-steps/s (wall) | per core (wall / threads) | min .. max per core | "
            "per CPU second | 2-core speed-up (wall) |\n|---|---|---|---|---|---|---|---|\n")
    for c in codes:
        for t in (1, 2):
            v = values(c, t, "sphereStepsPerSecond")
            if not v:
                continue
            pc = values(c, t, metrics["wall"])
            sp = ""
            if t == 2 and values(c, 1, "sphereStepsPerSecond"):
                sp = f"{statistics.median(v) / median(c, 1, 'sphereStepsPerSecond'):.2f}"
            f.write(f"| {c} | {t} | {len(v)} | {statistics.median(v):.4g} | {statistics.median(pc):.4g} | "
                    f"{min(pc):.4g} .. {max(pc):.4g} | {median(c, t, metrics['cpu']):.4g} | {sp} |\n")
    f.write("\n")
    for t in (1, 2):
        for m, key in metrics.items():
            for other, name in (("lammps", "LAMMPS"), ("fiberDEM-baseline", "fiberDEM-baseline")):
                a, b = median("fiberDEM", t, key), median(other, t, key)
                if a and b:
                    f.write(f"- ratio fiberDEM / {name}, {t} thread(s), per core ({m}): {a / b:.2f}\n")
    loads = [float(r["load1"]) for r in rows]
    f.write(f"- 1-minute load average at the run starts: {min(loads):.2f} .. {max(loads):.2f} (2 cores)\n")

fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
width = 0.8 / len(codes)
for ax, (m, key) in zip(axes, metrics.items()):
    for k, c in enumerate(codes):
        offset = (k - 0.5 * (len(codes) - 1)) * width
        xs = [t + offset for t in (1, 2) if values(c, t, key)]
        ys = [median(c, t, key) / 1e6 for t in (1, 2) if values(c, t, key)]
        ax.bar(xs, ys, width, label=c)
        for t in (1, 2):
            pts = [v / 1e6 for v in values(c, t, key)]
            ax.plot([t + offset] * len(pts), pts, "k.", ms=4)
    ax.set_xticks([1, 2])
    ax.set_xlabel("threads (LAMMPS: MPI ranks)")
    ax.set_title("per core, " + ("wall time / threads" if m == "wall" else "CPU time"))
    ax.legend()
axes[0].set_ylabel("million sphere-steps / s / core")
fig.suptitle("96,000-sphere bonded-fiber shear scene, dt 4e-9 s (median, dots: runs)")
fig.tight_layout()
fig.savefig(base + ".png", dpi=120)
print(open(base + ".md").read())
