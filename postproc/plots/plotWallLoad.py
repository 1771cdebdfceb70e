#!/usr/bin/python3
"""Fiber-wall loads along the nozzle from fiberPost's wallLoadAxial.csv: the normal (and tangential) load
per unit length of the axis and the Archard wear rate per wall area against z, bin means over the steady
window with batch-means standard errors, the barrel, cone and capillary shaded and the wall radius R(z)
drawn in grey (right axis).

Usage: plotWallLoad.py wallLoadAxial.csv OUT.png CAPILLARY_LENGTH CONE_TOP_Z TOTAL_LENGTH   (m)
"""
import math
import sys

from fnzplot import figure, read_csv, save


def finite(x):
    return isinstance(x, float) and math.isfinite(x)


def sections(ax, capillary, cone_top, total):
    for lo, hi, name, shade in ((0.0, capillary, "capillary", "0.80"), (capillary, cone_top, "cone", "0.90"),
                                (cone_top, total, "barrel", "0.97")):
        if hi > lo:
            ax.axvspan(lo * 1e3, hi * 1e3, color=shade, zorder=0)
            ax.text(0.5 * (lo + hi) * 1e3, 0.97, name, ha="center", va="top", fontsize=8,
                    transform=ax.get_xaxis_transform())


def radius(ax, t):
    r = ax.twinx()
    r.plot([0.5 * (a + b) * 1e3 for a, b in zip(t["zLo"], t["zHi"])], [x * 1e3 for x in t["radius"]], color="grey",
           lw=1, ls="--")
    r.set_ylim(bottom=0)
    r.set_ylabel("wall radius R(z) (mm, dashed)", color="grey")


def series(ax, t, column, error, label, **kw):
    idx = [i for i in range(len(t["zLo"])) if t["faces"][i] > 0 and finite(t[column][i])]
    z = [0.5 * (t["zLo"][i] + t["zHi"][i]) * 1e3 for i in idx]
    err = [t[error][i] if error and finite(t[error][i]) else 0.0 for i in idx]
    ax.errorbar(z, [t[column][i] for i in idx], yerr=err, fmt="o-", ms=3, lw=1, capsize=2, label=label, **kw)


def main(csv, png, capillary, cone_top, total):
    t = read_csv(csv)
    fig, axes = figure(12, 4.4, ncols=2)
    series(axes[0], t, "normalLoadPerLength", "normalLoadPerLengthStdError", "normal")
    series(axes[0], t, "tangentialLoadPerLength", None, "tangential (magnitude)")
    axes[0].set_ylabel("fiber load on the wall per unit length of axis (N/m)")
    axes[0].legend(fontsize=7, loc="center left")
    series(axes[1], t, "wearRate", "wearRateStdError", "wear rate")
    axes[1].set_ylabel("Archard wear rate F_n |v_slip| per wall area (W/m2)")
    for ax in axes:
        sections(ax, capillary, cone_top, total)
        ax.set_xlabel("z (mm; outlet at 0, flow towards -z)")
        ax.set_xlim(0, total * 1e3)
        ax.set_ylim(bottom=0)
        radius(ax, t)
    save(fig, png)


if __name__ == "__main__":
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]))
