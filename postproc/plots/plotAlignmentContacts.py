#!/usr/bin/python3
"""Deviation from alignment 1 - p_z^2 against the fibers' contacts (the paper's Fig. 14), from
fiberPost's alignmentContacts.csv: three panels (contact count, contact force, largest pair force),
a line per section (barrel, cone, capillary, outlet, the cone's radial bins). Points are bin means
over the steady window with error bars of the larger of the batch-means and per-fiber standard
errors; bins with fewer than MIN_SAMPLES samples are left out. Force bins are drawn at their mean
force; the zero-force bin at the left, beyond the dotted line.

Usage: plotAlignmentContacts.py alignmentContacts.csv OUT.png
"""
import math
import sys

from fnzplot import figure, read_csv, save

MIN_SAMPLES = 10


def finite(x):
    return isinstance(x, float) and math.isfinite(x)


def sections(table):
    names = []
    for n in table["region"]:
        if n not in names and (n in ("barrel", "cone", "capillary", "outlet") or n.startswith("cone/")):
            names.append(n)
    return names


def rows(table, region, variable):
    idx = [i for i in range(len(table["region"]))
           if table["region"][i] == region and table["variable"][i] == variable and table["samples"][i] >= MIN_SAMPLES
           and finite(table["meanDeviation"][i])]
    err = [max((e for e in (table["deviationStdError"][i], table["fiberStdError"][i]) if finite(e)), default=0.0)
           for i in idx]
    return idx, err


def count_panel(ax, table, names):
    for n in names:
        idx, err = rows(table, n, "contacts")
        ax.errorbar([table["binLo"][i] for i in idx], [table["meanDeviation"][i] for i in idx], yerr=err, fmt="o-",
                    ms=3, lw=1, capsize=2, label=n)
    last = max((table["binLo"][i] for i in range(len(table["region"])) if table["variable"][i] == "contacts"),
               default=0)
    ax.set_xlabel("contacts (touching sphere pairs with other fibers; %d = %d or more)" % (last, last))
    ax.set_ylabel("1 - p_z^2 (mean over fiber x frame samples)")


def force_panel(ax, table, names, variable, label):
    positive = [table["binLo"][i] for i in range(len(table["region"]))
                if table["variable"][i] == variable and table["binLo"][i] > 0]
    if not positive:
        ax.text(0.5, 0.5, "no positive " + variable, ha="center", transform=ax.transAxes)
        return
    zero_x = min(positive) / 4
    for n in names:
        idx, err = rows(table, n, variable)
        pos = [(table["meanValue"][i], table["meanDeviation"][i], e) for i, e in zip(idx, err) if table["binHi"][i] > 0]
        zero = [(zero_x, table["meanDeviation"][i], e) for i, e in zip(idx, err) if table["binHi"][i] == 0]
        line = ax.errorbar([p[0] for p in pos], [p[1] for p in pos], yerr=[p[2] for p in pos], fmt="o-", ms=3, lw=1,
                           capsize=2, label=n)
        if zero:
            ax.errorbar([zero[0][0]], [zero[0][1]], yerr=[zero[0][2]], fmt="s", ms=4, capsize=2,
                        color=line[0].get_color())
    ax.set_xscale("log")
    ax.axvline(min(positive) / 2, color="grey", ls=":", lw=1)
    ax.text(zero_x, 0.02, "0 N", ha="center", transform=ax.get_xaxis_transform(), fontsize=7)
    ax.set_xlabel(label)


def main(csv, png):
    table = read_csv(csv)
    names = sections(table)
    fig, axes = figure(15, 4.6, ncols=3)
    count_panel(axes[0], table, names)
    force_panel(axes[1], table, names, "contactForce", "contact force |sum of pair forces| (N, bin mean)")
    force_panel(axes[2], table, names, "maxContactForce", "largest pair force (N, bin mean)")
    for ax in axes:
        ax.set_ylim(bottom=0)
    axes[0].legend(fontsize=7)
    save(fig, png)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
