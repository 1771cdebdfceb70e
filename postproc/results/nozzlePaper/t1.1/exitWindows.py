#!/usr/bin/python3
"""Outlet A_zz of the paper run's exits by radial bin and exit-time window, seeded fibers apart from inflow ones.

Usage: exitWindows.py CASE [SEEDED_FIBERS (72572)] > exitWindows.csv
Reads CASE/dem/exits.csv (one row per fiber through the outlet: time, fiber id, x, y, z, px, py, pz, ...).
Fiber ids are persistent and given in order of creation, so ids below SEEDED_FIBERS (the seeding's count,
log.fiberDEM: "seeds 72,572 fibers") are the fibers seeded in the barrel at t = 0, the others came in through
the inflow. A_zz = mean of pz^2 over the exits; the outlet radius is 0.2 mm (the default nozzle).
"""
import sys

import numpy as np

OUTLET_RADIUS = 2e-4
BINS = [(0.5, 0.625), (0.625, 0.75), (0.75, 0.875), (0.875, 1.0)]
WINDOWS = [(0.65 + 0.1 * k, 0.75 + 0.1 * k) for k in range(5)]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    seeded_count = int(sys.argv[2]) if len(sys.argv) > 2 else 72572
    d = np.genfromtxt(f"{sys.argv[1]}/dem/exits.csv", delimiter=",", names=True)
    r = np.hypot(d["x"], d["y"]) / OUTLET_RADIUS
    pz2 = d["pz"] ** 2
    seeded = d["fiber"] < seeded_count
    print("xiLo,xiHi,tLo,tHi,exits,Azz,AzzStdError,seededFraction,seededAzz,inflowAzz")
    for lo, hi in BINS:
        for a, b in WINDOWS:
            m = (r >= lo) & (r < hi) & (d["time"] >= a) & (d["time"] < b)
            n = int(m.sum())
            if n == 0:
                continue
            se = pz2[m].std(ddof=1) / np.sqrt(n) if n > 1 else float("nan")
            ms, mi = m & seeded, m & ~seeded
            sa = pz2[ms].mean() if ms.any() else float("nan")
            ia = pz2[mi].mean() if mi.any() else float("nan")
            print(f"{lo},{hi},{a:.2f},{b:.2f},{n},{pz2[m].mean():.4f},{se:.4f},{ms.sum() / n:.3f},{sa:.4f},{ia:.4f}")


if __name__ == "__main__":
    main()
