#!/usr/bin/python3
"""When can the first fibers arrive at each outlet radius? From fiberPost's streamlineFT.csv (flux-weighted
streamlines from the seed plane high in the barrel): a streamline's residence time less its barrel travel
above z0 at the Poiseuille speed 2 U (1 - (r/R)^2) of its start radius is the time from z0 to the outlet.
With z0 the bottom of the seeded region (the cone's start: the cone and capillary start empty), that is the
earliest time any fiber can leave at the streamline's outlet radius.

    arrivalTimes.py CASE [zBottom (1.856e-3 m)]   > arrivalTimes.csv

CASE: a nozzle case with system/nozzleDict (boreDiameter, flowRate) and postProcessing/fiberPost/streamlineFT.csv.
Columns: outletXi (r/R_outlet), startXi (r/R_barrel), fluxFraction (of the flow inside this streamline),
arrivalFromZ0 (s).
"""
import csv
import math
import re
import sys


def entry(text, name):
    m = re.search(r"^\s*" + name + r"\s+([0-9.eE+-]+)\s*;", text, re.M)
    if not m:
        sys.exit(f"arrivalTimes.py: error: system/nozzleDict has no entry '{name}'")
    return float(m.group(1))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    case = sys.argv[1]
    z0 = float(sys.argv[2]) if len(sys.argv) > 2 else 1.856e-3
    nozzle = open(f"{case}/system/nozzleDict").read()
    R = 0.5 * entry(nozzle, "boreDiameter")
    Rout = 0.5 * entry(nozzle, "outletDiameter")
    Q = entry(nozzle, "flowRate")
    U = Q / (math.pi * R * R)
    rows = []
    for r in csv.DictReader(open(f"{case}/postProcessing/fiberPost/streamlineFT.csv")):
        if r["status"] != "outlet":
            continue
        xi = float(r["startRadius"]) / R
        travel = float(r["startZ"]) - z0
        rows.append((float(r["outletRadius"]) / Rout, xi, float(r["fluxFraction"]),
                     float(r["residenceTime"]) - travel / (2.0 * U * (1.0 - xi * xi))))
    rows.sort()
    w = csv.writer(sys.stdout)
    w.writerow(["outletXi", "startXi", "fluxFraction", "arrivalFromZ0"])
    for row in rows:
        w.writerow([f"{v:.6g}" for v in row])


if __name__ == "__main__":
    main()
