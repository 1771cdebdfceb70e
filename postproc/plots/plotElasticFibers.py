#!/usr/bin/python3
"""Elastic fibers through the nozzle from fiberPost's tables in DIR (postProcessing/fiberPost): the
fragment length distributions entering (each fiber's first frame) and leaving (each exited fiber's last
frame), the bending deviation 1 - end-to-end/contour per section (histogram of decades over the steady
window) and the broken bonds per section.

Usage: plotElasticFibers.py DIR OUT.png
"""
import math
import os
import sys

from fnzplot import figure, read_csv, save

SECTIONS = ("barrel", "cone", "capillary", "outlet")


def finite(x):
    return isinstance(x, float) and math.isfinite(x)


def legend(ax):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)


def lengths(ax, t):
    for name, shift in (("entering", -0.2), ("leaving", 0.2)):
        idx = [i for i, p in enumerate(t["population"]) if p == name]
        if not idx:
            continue
        lo = [t["binLo"][i] * 1e3 for i in idx]
        hi = [t["binHi"][i] * 1e3 for i in idx]
        width = hi[0] - lo[0]
        ax.bar([0.5 * (a + b) + shift * width for a, b in zip(lo, hi)], [t["fragments"][i] for i in idx],
               width=0.4 * width, label=name)
    ax.set_yscale("symlog", linthresh=1)
    ax.set_xlabel("fragment length (mm; principal extent + one sphere diameter)")
    ax.set_ylabel("fragments")
    legend(ax)


def bending(ax, t):
    for name in SECTIONS:
        idx = [i for i, r in enumerate(t["region"]) if r == name]
        if not idx or not any(finite(t["fraction"][i]) for i in idx):
            continue
        x = [math.log10(t["binHi"][i]) for i in idx]
        ax.step(x, [t["fraction"][i] if finite(t["fraction"][i]) else 0.0 for i in idx], where="pre", label=name)
    ax.set_xlabel("log10 of the bin's upper edge of 1 - end-to-end/contour (first bin from 0)")
    ax.set_ylabel("fraction of fragment samples (steady window)")
    legend(ax)


def breaks(ax, t):
    idx = [i for i, r in enumerate(t["region"]) if r in SECTIONS]
    ax.bar([t["region"][i] for i in idx], [t["brokenBonds"][i] for i in idx])
    ax.set_ylabel("broken bonds (where first seen broken)")


def main(directory, png):
    fig, axes = figure(15, 4.4, ncols=3)
    lengths(axes[0], read_csv(os.path.join(directory, "fragmentLengths.csv")))
    bending(axes[1], read_csv(os.path.join(directory, "bendingHistogram.csv")))
    breaks(axes[2], read_csv(os.path.join(directory, "brokenBonds.csv")))
    save(fig, png)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
