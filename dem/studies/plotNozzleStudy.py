"""Nozzle study plot and table (runNozzleStudy.sh): outlet A_zz +- its standard error per point against the DEM's
CPU time (one marker per axis), against the fiber count of the estimate (outlet exits in the steady window),
against dt and against the flow's cell count. The default point is the one with every axis at its most common
value; each other point varies one axis and is compared with it (difference in units of the combined SE).
Usage: /usr/bin/python3 plotNozzleStudy.py nozzleStudy.csv"""
import csv
import math
import sys
from collections import Counter

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

path = sys.argv[1]
floats = ("safety", "endTime", "deltaT", "Azz", "AzzSE", "demWallSeconds", "demCpuSeconds", "streamlineAzz",
          "flowWallSeconds")
ints = ("steps", "exits", "windowExits", "coreCells", "radialCells", "cells")
rows = [r for r in csv.DictReader(open(path)) if r.get("cells")]  # rows of the older format lack the mesh
for r in rows:
    for k in floats:
        r[k] = float(r[k])
    for k in ints:
        r[k] = int(r[k])
    r["mesh"] = (r["coreCells"], r["radialCells"])
axes = {"dt": "safety", "fiber count": "endTime", "mesh": "mesh"}
default = {col: Counter(r[col] for r in rows).most_common(1)[0][0] for col in axes.values()}


def axisOf(r):
    varied = [name for name, col in axes.items() if r[col] != default[col]]
    return varied[0] if len(varied) == 1 else ("default" if not varied else "+".join(varied))


ref = next((r for r in rows if axisOf(r) == "default"), None)
order = {"default": 0, "dt": 1, "fiber count": 2, "mesh": 3}
rows.sort(key=lambda r: (order.get(axisOf(r), 9), r["demCpuSeconds"]))

with open(path.replace(".csv", ".md"), "w") as md:
    md.write("# Nozzle outlet A_zz against run time (runNozzleStudy.sh)\n\n")
    md.write("Made by `dem/studies/runNozzleStudy.sh <bin dir> [points]`: the default nozzle scene with one axis varied\n"
             "at a time: dt (time/safety), fiber count (time/endTime: outlet exits in fiberPost's steady window) and\n"
             "mesh (nozzleDict mesh/coreCells x mesh/radialCells, each with its own converged flow). CPU time is\n"
             "fiberDEM's user + system time (one thread); the flow's wall time is Allrun -flowOnly (mesh, simpleFoam,\n"
             "streamline Folgar-Tucker). z: (A_zz - default) / sqrt(SE^2 + SE_default^2).\n\n")
    md.write("| point | axis | time/safety | deltaT (s) | endTime (s) | mesh | cells | exits (window) | A_zz | SE | "
             "A_zz - default | z | DEM wall (s) | DEM CPU (s) | flow wall (s) | streamline FT A_zz |\n")
    md.write("|---" * 16 + "|\n")
    for r in rows:
        if ref is not None and r is not ref:
            d = r["Azz"] - ref["Azz"]
            diff, z = f"{d:+.4f}", f"{d / math.hypot(r['AzzSE'], ref['AzzSE']):+.1f}"
        else:
            diff, z = "", ""
        md.write(f"| {r['point']} | {axisOf(r)} | {r['safety']:g} | {r['deltaT']:.3g} | {r['endTime']:g} | "
                 f"{r['coreCells']} x {r['radialCells']} | {r['cells']} | {r['exits']} ({r['windowExits']}) | "
                 f"{r['Azz']:.4f} | {r['AzzSE']:.4f} | {diff} | {z} | {r['demWallSeconds']:.0f} | "
                 f"{r['demCpuSeconds']:.0f} | {r['flowWallSeconds']:.0f} | {r['streamlineAzz']:.4f} |\n")

markers = {"default": ("*", "k"), "dt": ("o", "C0"), "fiber count": ("s", "C1"), "mesh": ("^", "C2")}
fig, ax = plt.subplots(2, 2, figsize=(11, 8))
panels = [(ax[0, 0], "demCpuSeconds", "fiberDEM CPU time (s)", None),
          (ax[0, 1], "windowExits", "outlet exits in the steady window (fiber count)", "fiber count"),
          (ax[1, 0], "deltaT", "DEM time step dt (s)", "dt"),
          (ax[1, 1], "cells", "flow mesh cells", "mesh")]
for a, x, label, only in panels:
    seen = set()
    for r in rows:
        kind = axisOf(r)
        if only is not None and kind not in (only, "default"):
            continue
        m, c = markers.get(kind, ("x", "grey"))
        a.errorbar(r[x], r["Azz"], yerr=r["AzzSE"], fmt=m, color=c, capsize=3, markersize=8 if m == "*" else 6,
                   label=None if kind in seen else kind)
        seen.add(kind)
        a.annotate(r["point"], (r[x], r["Azz"]), textcoords="offset points", xytext=(5, 3), fontsize=8)
    if x in ("deltaT", "cells"):
        a.set_xscale("log")
    a.set_xlabel(label)
    a.set_ylabel("outlet A_zz (DEM, +- SE)")
    a.grid(alpha=0.3)
    a.legend(fontsize=8, loc="upper left" if x == "cells" else "best")
    if x == "cells":  # the flow's own convergence: streamline Folgar-Tucker on the same meshes (right axis)
        ft = sorted((r["cells"], r["streamlineAzz"]) for r in rows if axisOf(r) in ("mesh", "default"))
        b = a.twinx()
        b.plot([c for c, _ in ft], [v for _, v in ft], "d--", color="C3", label="streamline FT (right axis)")
        b.set_ylabel("streamline Folgar-Tucker outlet A_zz", color="C3")
        b.legend(fontsize=8, loc="lower right")
fig.suptitle("Nozzle outlet A_zz: error against run time (runNozzleStudy.sh)")
fig.tight_layout()
fig.savefig(path.replace(".csv", ".png"), dpi=120)
