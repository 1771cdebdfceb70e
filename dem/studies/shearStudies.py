#!/usr/bin/python3
"""Shear-cell studies of issue 5 (dem/studies/README.md): copies of foam-cases/shearCell with a few
entries changed, run with fiberDEM (one thread each, `jobs` cases at a time, nice 10) and fiberPost
-case; one summary row per case, then a CSV, a markdown table and a PNG per study next to this script.

Usage: shearStudies.py BUILD_DIR WORK_DIR JOBS STUDY [STUDY ...]
Studies: seeds, box, friction, convergence (see STUDIES below; `quick` variants are not offered: the
sizes below are what fits a shared 2-core machine in about an hour and are stated in the README).
Cases live in WORK_DIR/<parameters>; one whose log.fiberPost exists is not run again (delete it to redo).
"""
import csv
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
TEMPLATE = os.path.join(ROOT, "foam-cases", "shearCell")

# The representative case: 160 x 160 um periodic, walls at z = +-60 um, strain 50 at 10 1/s.
BASE_BOX = 1.6e-4
WALL_Z = 6e-5
SHEAR_RATE = 10.0
# The template's analysis region keeps half a fiber length (18.5 um at aspect ratio 5.67) from the walls;
# other aspect ratios scale it (the geometric length is nearly proportional to the equivalent ratio).
REGION_DISTANCE = 1.85e-5
TEMPLATE_AR = 5.67
# Steady window: the last half of the strain (the paper's Fig. 6 is steady from strain ~20 on).
STEADY_FRACTION = 0.5


# Budget (a 2-core machine shared with two engineers, ~1 h for all four studies): the seeds run the
# representative case to strain 50; the other studies stop at strain 20 (one damped Jeffery-like
# oscillation of A_ii; their fitted Ci are compared with each other at that strain), 249 fibers unless
# stated.
STRAIN = 20.0


def case(name, seed=1, mu=0.67, phi=0.1158, ar=5.67, box=BASE_BOX, strain=STRAIN, safety=None):
    return dict(name=name, seed=seed, mu=mu, phi=phi, ar=ar, box=box, strain=strain, safety=safety)


def seeds_study():
    return [case(f"seed{s:02d}", seed=s, strain=50.0) for s in range(1, 11)]


def box_study():
    # Fig. 7: domain size against noise: 80 um (about 62 fibers, three seeds), 160 um (the seeds study's
    # seeds 1-3, 249 fibers) and 240 um (about 560 fibers, two seeds).
    out = [case(f"box80_seed{s}", seed=s, box=8e-5) for s in (1, 2, 3)]
    out += [case(f"box160_seed{s}", seed=s) for s in (1, 2, 3)]
    out += [case(f"box240_seed{s}", seed=s, box=2.4e-4) for s in (1, 2)]
    return out


# Strain checks of the friction study: (phi, ar, mu) run to strain 50 as well as to STRAIN; at aspect ratio 10
# all four frictions (strain 20 is not steady there: see friction_study).
FRICTION_STRAIN_CHECKS = ((0.1158, 5.67, 0.67),) + tuple((0.1158, 10.0, mu) for mu in (0.0, 0.3, 0.67, 1.5))


def friction_study():
    # Fig. 10: friction -> effective Ci for three (volume fraction, aspect ratio) pairs (seed 1), two
    # concentrations at aspect ratio 5.67 and a second aspect ratio, 10, at the representative 11.58 %.
    # Aspect ratio 10 in the same box: the layout has 19 rings, 114 spheres, length 65.4 um (37.1 um at
    # 5.67; dem/README.md "Layout"), 141 fibers. The region distance scales to 32.6 um, half that length
    # (to 0.1 um, as at 5.67), so the analysed fibers (centroids at |z| < 27.4 um, 46 % of the gap, about 57 %
    # of the fibers) are those too far from a wall to touch it in any orientation. The gap (120 um) is 1.8
    # lengths and the periodic edge (160 um) 2.4 lengths: a fiber tumbles without touching both walls and
    # never meets its own periodic image; the box still makes sense, with a thinner analysed layer.
    # Strain 20 is a third of the Jeffery period at 10 (2 pi (r + 1/r) = 63 strain units, 37 at 5.67):
    # hence the strain-50 checks.
    out = []
    for phi, ar in ((0.1158, 5.67), (0.05, 5.67), (0.1158, 10.0)):
        for mu in (0.0, 0.3, 0.67, 1.5):
            out.append(case(f"phi{phi:g}_ar{ar:g}_mu{mu:g}", mu=mu, phi=phi, ar=ar))
    for phi, ar, mu in FRICTION_STRAIN_CHECKS:
        out.append(case(f"phi{phi:g}_ar{ar:g}_mu{mu:g}_strain50", mu=mu, phi=phi, ar=ar, strain=50.0))
    return out


def convergence_study():
    # Error against run time: fiber count (box edge 80 .. 240 um) and time step (time/safety of the auto
    # step: 0.8, 0.4, the default 0.2, 0.1), seed 1.
    out = [case(f"box{box * 1e6:.0f}", box=box) for box in (8e-5, 1.2e-4, 1.6e-4, 2.4e-4)]
    out += [case(f"safety{s:g}", safety=s) for s in (0.8, 0.4, 0.1)]
    return out


STUDIES = {"seeds": seeds_study, "box": box_study, "friction": friction_study, "convergence": convergence_study}


def set_entry(path, entry, value):
    subprocess.run(["foamDictionary", "-entry", entry, "-set", value, path], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def case_dir(c, work):
    """One directory per parameter set, so a case shared by two studies runs once."""
    key = (f"seed{c['seed']}_mu{c['mu']:g}_phi{c['phi']:g}_ar{c['ar']:g}_box{c['box'] * 1e6:.0f}_"
           f"strain{c['strain']:g}" + ("" if c["safety"] is None else f"_safety{c['safety']:g}"))
    return os.path.join(work, key)


# A run stopped by the overlap watchdog is repeated once with this contacts/maxOverlap (of a sphere
# diameter). The template foam-cases/shearCell now has 0.3 itself, so cases made from it (the aspect-ratio-10
# pair) run at 0.3 from the start and read "ok"; the older finished cases ran at the template's former 0.2,
# and those that stopped were repeated at 0.3 ("ok (maxOverlap 0.3)"). Between the two only the auto step
# changes (planned for the larger overlap: 9.92e-5 s at 0.2, 8.10e-5 s at 0.3 for aspect ratio 5.67), not the
# contact law, and shearConvergence.md shows Ci insensitive to the step (within 8e-5 over a factor 8 in it).
# A case made at 0.3 that stops again at 0.3 repeats the same run and is reported as stopped.
RETRY_MAX_OVERLAP = 0.3


def overlap_stop(d):
    """The case's previous fiberDEM run stopped because an overlap exceeded contacts/maxOverlap."""
    log = os.path.join(d, "log.fiberDEM")
    return os.path.exists(log) and "exceeds contacts/maxOverlap" in open(log).read()


def prepare(c, work):
    d = case_dir(c, work)
    if os.path.exists(os.path.join(d, "log.fiberPost")):
        return d
    retry = overlap_stop(d) or os.path.exists(os.path.join(d, "retried"))
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(TEMPLATE, d)
    props = os.path.join(d, "constant", "fiberCloudProperties")
    set_entry(props, "fibers/seed", str(c["seed"]))
    set_entry(props, "contacts/friction", f"{c['mu']:g}")
    set_entry(props, "fibers/volumeFraction", f"{c['phi']:g}")
    set_entry(props, "fibers/aspectRatio", f"{c['ar']:g}")
    set_entry(props, "domain/max", f"({c['box']:g} {c['box']:g} {WALL_Z:g})")
    set_entry(props, "time/endTime", f"{c['strain'] / SHEAR_RATE:g}")
    if c["safety"] is not None:
        set_entry(props, "time/safety", f"{c['safety']:g}")
    if retry:
        set_entry(props, "contacts/maxOverlap", f"{RETRY_MAX_OVERLAP:g}")
        open(os.path.join(d, "retried"), "w").write(f"contacts/maxOverlap {RETRY_MAX_OVERLAP:g} after an overlap stop\n")
    post = os.path.join(d, "system", "fiberPostDict")
    if c["ar"] != TEMPLATE_AR:
        set_entry(post, "region/distance", f"{REGION_DISTANCE * c['ar'] / TEMPLATE_AR:g}")
    set_entry(post, "histogramTimes", f"(0 {c['strain'] / SHEAR_RATE:g})")
    return d


def run(c, work, build, report_only):
    try:
        return run_case(c, work, build, report_only)
    except Exception as e:  # one broken case must not lose the others' results
        return dict(c, status=f"error: {e}")


def stop_text(d, code):
    """Why fiberDEM stopped: the step's strain and the term of its error message."""
    log = os.path.join(d, "log.fiberDEM")
    m = re.search(r"error: numerical failure at step (\d+) \(t = (\S+) s\).*term '([^']*)'", open(log).read())
    what = f" at strain {float(m.group(2)) * SHEAR_RATE:.1f}, term '{m.group(3)}'" if m else ""
    retried = os.path.exists(os.path.join(d, "retried"))
    return f"fiberDEM stopped ({code}){what}" + (f" (retried, maxOverlap {RETRY_MAX_OVERLAP:g})" if retried else "")


def run_case(c, work, build, report_only):
    d = case_dir(c, work)
    if report_only and not os.path.exists(os.path.join(d, "log.fiberPost")):
        log = os.path.join(d, "log.fiberDEM")
        return dict(c, status=stop_text(d, 2) if os.path.exists(log) and "error:" in open(log).read() else "not run")
    d = prepare(c, work)
    if not os.path.exists(os.path.join(d, "log.fiberPost")):
        env = dict(os.environ, OMP_NUM_THREADS="1")
        with open(os.path.join(d, "log.fiberDEM"), "w") as log:
            r = subprocess.run(["nice", "-n", "10", os.path.join(build, "bin", "fiberDEM"), "-case", d,
                                "-threads", "1"], stdout=log, stderr=subprocess.STDOUT, env=env)
        if r.returncode != 0:
            return dict(c, status=stop_text(d, r.returncode))
        with open(os.path.join(d, "log.fiberPost.tmp"), "w") as log:
            r = subprocess.run(["nice", "-n", "10", os.path.join(build, "bin", "fiberPost"), "-case", d],
                               stdout=log, stderr=subprocess.STDOUT, env=env)
        if r.returncode != 0:
            return dict(c, status=f"fiberPost failed ({r.returncode})")
        os.replace(os.path.join(d, "log.fiberPost.tmp"), os.path.join(d, "log.fiberPost"))
    return summarise(c, d)


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def summarise(c, d):
    log = open(os.path.join(d, "log.fiberDEM")).read()
    done = re.search(r"done: (\d+) steps of (\S+) s .* wall time (\S+) s", log)
    status = "ok" if not os.path.exists(os.path.join(d, "retried")) else f"ok (maxOverlap {RETRY_MAX_OVERLAP:g})"
    row = dict(c, status=status, steps=int(done.group(1)), deltaT=float(done.group(2)), wallSeconds=float(done.group(3)))
    eff = open(os.path.join(d, "dem", "effectiveProperties")).read()
    fibers = re.search(r"\bfibers\s+(\d+);", eff) or re.search(r"placed\s+(\d+);", eff)
    row["fibersTotal"] = int(fibers.group(1)) if fibers else -1
    spheres = re.search(r"\bspheres\s+(\d+);", eff)
    row["spheres"] = int(spheres.group(1)) if spheres else -1
    post = os.path.join(d, "postProcessing", "fiberPost")
    fit = read_rows(os.path.join(post, "ciFit.csv"))[0]
    for k in ("ciFit", "ciStdError", "ciLow68", "ciHigh68", "ciPhanThien", "objectiveFit", "objectivePhanThien"):
        row[k] = float(fit[k])
    row["atSearchBound"] = fit["atSearchBound"]
    orient = read_rows(os.path.join(post, "orientation.csv"))
    end = float(orient[-1]["strain"])
    steady = [r for r in orient if float(r["strain"]) >= STEADY_FRACTION * end]
    row["regionFibers"] = statistics.mean(float(r["fibers"]) for r in steady)
    for comp in ("A11", "A22", "A33", "A13"):
        vals = [float(r[comp]) for r in steady]
        row[comp] = statistics.mean(vals)
        row[comp + "TimeStd"] = statistics.pstdev(vals)
    return row


COLUMNS = ["name", "status", "seed", "mu", "phi", "ar", "box", "strain", "safety", "fibersTotal", "spheres",
           "regionFibers", "steps", "deltaT", "wallSeconds", "ciFit", "ciStdError", "ciLow68", "ciHigh68", "atSearchBound",
           "ciPhanThien", "objectiveFit", "objectivePhanThien", "A11", "A22", "A33", "A13", "A11TimeStd",
           "A22TimeStd", "A33TimeStd", "A13TimeStd"]


def is_ok(row):
    return str(row.get("status", "")).startswith("ok")


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in COLUMNS})


def g(x, n=4):
    return "" if x is None else (f"{x:.{n}g}" if isinstance(x, float) else str(x))


def table(rows, cols):
    out = "| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n"
    for r in rows:
        out += "| " + " | ".join(g(r.get(c)) for c in cols) + " |\n"
    return out


def spread(rows, key):
    v = [r[key] for r in rows if is_ok(r)]
    if len(v) < 2:
        return None
    return statistics.mean(v), statistics.stdev(v), min(v), max(v), len(v)


def spread_text(rows, key):
    s = spread(rows, key)
    return "n/a" if s is None else f"mean {s[0]:.4g}, sd {s[1]:.2g}, range {s[2]:.4g} .. {s[3]:.4g} (n = {s[4]})"


def finish(fig, base, labelled):
    """Axis labels and legends of (axes, xlabel, ylabel) triples, then the PNG next to the tables."""
    for ax, xlabel, ylabel in labelled:
        ax.set_xlabel(xlabel)
        if ylabel:
            ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(base + ".png", dpi=110)


def report_seeds(rows, base):
    ok = [r for r in rows if is_ok(r)]
    md = (f"# Seeds of the representative shear cell (strain 50): {len(ok)} of {len(rows)} finished\n\n")
    md += table(rows, ["name", "status", "fibersTotal", "regionFibers", "wallSeconds", "ciFit", "ciStdError",
                       "A11", "A22", "A33", "A11TimeStd"])
    md += "\nSpread over seeds (steady window: last half of the strain):\n\n"
    for k in ("ciFit", "A11", "A22", "A33", "wallSeconds"):
        md += f"- {k}: {spread_text(rows, k)}\n"
    if ok:
        md += f"- bootstrap SE of one run (mean over seeds): {statistics.mean(r['ciStdError'] for r in ok):.2g}\n"
        md += f"- Phan-Thien Ci: {ok[0]['ciPhanThien']:.4g}\n"
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ci = [r["ciFit"] for r in ok]
    ax[0].hist(ci, bins=8, color="tab:blue", alpha=0.7)
    if ok:
        ax[0].axvline(ok[0]["ciPhanThien"], color="k", ls="--", label="Phan-Thien")
        ax[0].axvline(0.004, color="tab:red", ls=":", label="paper's Fig. 9 centre 0.004")
    for k, col in (("A11", "tab:blue"), ("A22", "tab:green"), ("A33", "tab:red")):
        ax[1].errorbar([r["seed"] for r in ok], [r[k] for r in ok], yerr=[r[k + "TimeStd"] for r in ok], fmt="o",
                       color=col, label=k, capsize=2)
    finish(fig, base, [(ax[0], "fitted Ci", "seeds"), (ax[1], "seed", "steady A_ii (bar: sd in time)")])
    return md


def report_box(rows, base):
    md = "# Domain size against noise (paper's Fig. 7)\n\n"
    md += table(rows, ["name", "status", "box", "fibersTotal", "regionFibers", "wallSeconds", "ciFit", "ciStdError",
                       "A11", "A11TimeStd", "A33TimeStd"])
    md += ("\n| box (um) | fibers | seeds | Ci mean | Ci sd over seeds | mean bootstrap SE | mean misfit F | "
           "A11 sd over seeds | mean A11 sd in time | wall s per run |\n|---|---|---|---|---|---|---|---|---|---|\n")
    boxes = sorted({r["box"] for r in rows})
    stats = []
    for b in boxes:
        ok = [r for r in rows if r["box"] == b and is_ok(r)]
        if not ok:
            continue
        ci = [r["ciFit"] for r in ok]
        a11 = [r["A11"] for r in ok]
        s = dict(box=b, n=len(ok), fibers=statistics.mean(r["fibersTotal"] for r in ok), ci=statistics.mean(ci),
                 ciSd=statistics.stdev(ci) if len(ci) > 1 else float("nan"),
                 se=statistics.mean(r["ciStdError"] for r in ok), F=statistics.mean(r["objectiveFit"] for r in ok),
                 a11Sd=statistics.stdev(a11) if len(a11) > 1 else float("nan"),
                 a11T=statistics.mean(r["A11TimeStd"] for r in ok), wall=statistics.mean(r["wallSeconds"] for r in ok))
        stats.append(s)
        md += (f"| {b * 1e6:.0f} | {s['fibers']:.0f} | {s['n']} | {s['ci']:.4g} | {s['ciSd']:.2g} | {s['se']:.2g} | "
               f"{s['F']:.3g} | {s['a11Sd']:.2g} | {s['a11T']:.2g} | {s['wall']:.0f} |\n")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    n = [s["fibers"] for s in stats]
    ax[0].loglog(n, [s["F"] for s in stats], "o-", label="misfit F of the fitted FT curve")
    ax[0].loglog(n, [s["se"] for s in stats], "s-", label="Ci bootstrap SE")
    ax[0].loglog(n, [s["ciSd"] for s in stats], "^-", label="Ci sd over seeds")
    if stats:
        ref = stats[0]["se"]
        ax[0].loglog(n, [ref * math.sqrt(n[0] / x) for x in n], "k:", label="N^-1/2 (from the bootstrap SE)")
    for b in boxes:
        ok = [r for r in rows if r["box"] == b and is_ok(r)]
        ax[1].plot([b * 1e6] * len(ok), [r["ciFit"] for r in ok], "o", color="tab:blue")
    ax[1].axhline(0.004, color="tab:red", ls=":", label="0.004")
    finish(fig, base, [(ax[0], "fibers in the box", ""), (ax[1], "box edge (um)", "fitted Ci")])
    return md


def friction_pair_text(phi, ar, strain, ok):
    """Where the DEM's Ci of one (phi, ar) pair at one strain departs from Phan-Thien's, from the numbers."""
    pt = ok[0]["ciPhanThien"]
    ratio = [r["ciFit"] / pt for r in ok]
    side = "below" if max(ratio) < 1 else ("above" if min(ratio) > 1 else "on both sides of")
    lo, hi = ok[0], ok[-1]
    se = max(r["ciStdError"] for r in ok)
    text = (f"- phi {phi:g}, ar {ar:g}, strain {strain:g}: DEM {side} Phan-Thien ({pt:.3g}) at every friction, "
            f"DEM / Phan-Thien {min(ratio):.2g} .. {max(ratio):.2g}; Ci {lo['ciFit']:.2g} at mu {lo['mu']:g} -> "
            f"{hi['ciFit']:.2g} at mu {hi['mu']:g} (largest bootstrap SE {se:.2g}), A11 {lo['A11']:.3f} -> "
            f"{hi['A11']:.3f}, A33 {lo['A33']:.3f} -> {hi['A33']:.3f}; Phan-Thien has no friction dependence")
    bound = [f"{r['mu']:g}" for r in ok if str(r["atSearchBound"]) == "1"]
    if bound:
        text += f"; the fit sits at the lower search bound of Ci for mu = {', '.join(bound)} (Ci not resolved)"
    return text + ".\n"


def report_friction(rows, base):
    done = [r for r in rows if is_ok(r)]
    md = f"# Friction coefficient -> effective Ci (paper's Fig. 10): {len(done)} of {len(rows)} cases finished\n\n"
    md += table(rows, ["name", "status", "phi", "ar", "mu", "strain", "fibersTotal", "regionFibers", "deltaT",
                       "wallSeconds", "ciFit", "ciStdError", "atSearchBound", "ciPhanThien", "A11", "A33"])
    keys = sorted({(r["phi"], r["ar"], r["strain"]) for r in rows})
    groups = {k: sorted([r for r in done if (r["phi"], r["ar"], r["strain"]) == k], key=lambda r: r["mu"]) for k in keys}
    md += ("\nPer pair and strain (wall: fiberDEM's own, one shared core; steady window: the last half of the strain):\n\n"
           "| phi | ar | strain | fibers | finished | wall s | Ci at mu = ... | bootstrap SE | Phan-Thien | DEM / Phan-Thien |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n")
    for k, ok in groups.items():
        n = len([r for r in rows if (r["phi"], r["ar"], r["strain"]) == k])
        if not ok:
            md += f"| {k[0]:g} | {k[1]:g} | {k[2]:g} | | 0 of {n} | | | | | |\n"
            continue
        pt = ok[0]["ciPhanThien"]
        md += (f"| {k[0]:g} | {k[1]:g} | {k[2]:g} | {ok[0]['fibersTotal']} | {len(ok)} of {n} | "
               f"{min(r['wallSeconds'] for r in ok):.0f} .. {max(r['wallSeconds'] for r in ok):.0f} | "
               + ", ".join(f"{r['mu']:g}: {r['ciFit']:.3g}" for r in ok)
               + f" | {min(r['ciStdError'] for r in ok):.2g} .. {max(r['ciStdError'] for r in ok):.2g} | {pt:.3g} | "
               f"{min(r['ciFit'] for r in ok) / pt:.2g} .. {max(r['ciFit'] for r in ok) / pt:.2g} |\n")
    md += "\nWhere DEM and Phan-Thien disagree (computed from the rows above; nothing is tuned):\n\n"
    for k, ok in groups.items():
        if len(ok) > 1:
            md += friction_pair_text(*k, ok)
    longer = [r for r in done if r["strain"] != STRAIN]
    if longer:
        md += (f"\nStrain {STRAIN:g} against longer runs of the same case (same seed, same initial state):\n\n"
               f"| phi | ar | mu | Ci at strain {STRAIN:g} | Ci longer | SE {STRAIN:g} | SE longer | A11 {STRAIN:g} | A11 longer | A33 {STRAIN:g} | A33 longer |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|\n")
        for c in sorted(longer, key=lambda r: (r["phi"], r["ar"], r["mu"])):
            short = groups.get((c["phi"], c["ar"], STRAIN), [])
            r = next((x for x in short if x["mu"] == c["mu"]), None)
            if r is None:
                continue
            md += (f"| {c['phi']:g} | {c['ar']:g} | {c['mu']:g} | {r['ciFit']:.3g} | {c['ciFit']:.3g} | "
                   f"{r['ciStdError']:.2g} | {c['ciStdError']:.2g} | {r['A11']:.3f} | {c['A11']:.3f} | "
                   f"{r['A33']:.3f} | {c['A33']:.3f} |\n")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    pairs = sorted({k[:2] for k in keys})
    for k, ok in groups.items():
        if not ok:
            continue
        col, pt = f"C{pairs.index(k[:2])}", ok[0]["ciPhanThien"]
        style = "o-" if k[2] == STRAIN else "s:"
        mu = [r["mu"] for r in ok]
        lab = f"phi {k[0]:g}, ar {k[1]:g}, strain {k[2]:g}"
        ax[0].errorbar(mu, [r["ciFit"] for r in ok], yerr=[r["ciStdError"] for r in ok], fmt=style, color=col,
                       mfc="none" if k[2] != STRAIN else col, capsize=3, label="DEM " + lab)
        ax[1].errorbar(mu, [r["ciFit"] / pt for r in ok], yerr=[r["ciStdError"] / pt for r in ok], fmt=style,
                       color=col, mfc="none" if k[2] != STRAIN else col, capsize=3, label=lab)
        if k[2] == STRAIN:
            ax[0].axhline(pt, color=col, ls="--", lw=1, label=f"Phan-Thien phi {k[0]:g}, ar {k[1]:g}: {pt:.3g}")
    ax[1].axhline(1.0, color="k", ls="--", lw=1, label="Phan-Thien")
    top = max([r["ciPhanThien"] for r in done] + [r["ciFit"] + r["ciStdError"] for r in done], default=0.0)
    ax[0].set_ylim(top=1.9 * top)  # room for the legend above the Phan-Thien lines
    ax[1].set_ylim(top=1.9)
    finish(fig, base, [(ax[0], "fiber-fiber friction coefficient", "effective Ci (bar: bootstrap SE)"),
                       (ax[1], "fiber-fiber friction coefficient", "DEM Ci / Phan-Thien Ci")])
    return md


def report_convergence(rows, base):
    md = "# Error against run time: fiber count and time step\n\n"
    md += table(rows, ["name", "status", "box", "safety", "fibersTotal", "regionFibers", "steps", "deltaT",
                       "wallSeconds", "ciFit", "ciStdError", "A11", "A11TimeStd"])
    ok = [r for r in rows if is_ok(r)]
    boxes = sorted([r for r in ok if r["safety"] is None], key=lambda r: r["box"])
    steps = sorted([r for r in ok if r["box"] == BASE_BOX], key=lambda r: r["deltaT"])
    if boxes:
        ref = boxes[-1]
        md += f"\nFiber count (reference: the largest box, {ref['fibersTotal']} fibers):\n\n"
        md += "| fibers | wall s | Ci | abs(Ci - Ci_ref) | bootstrap SE | A11 | abs(A11 - A11_ref) | A11 sd in time |\n|---|---|---|---|---|---|---|---|\n"
        for r in boxes:
            md += (f"| {r['fibersTotal']} | {r['wallSeconds']:.0f} | {r['ciFit']:.4g} | {abs(r['ciFit'] - ref['ciFit']):.2g} | "
                   f"{r['ciStdError']:.2g} | {r['A11']:.4f} | {abs(r['A11'] - ref['A11']):.2g} | {r['A11TimeStd']:.2g} |\n")
    if steps:
        ref = steps[0]
        md += f"\nTime step (same seed and box; reference: the smallest step, {ref['deltaT']:.3g} s):\n\n"
        md += "| deltaT (s) | steps | wall s | Ci | abs(Ci - Ci_ref) | A11 | abs(A11 - A11_ref) |\n|---|---|---|---|---|---|---|\n"
        for r in steps:
            md += (f"| {r['deltaT']:.3g} | {r['steps']} | {r['wallSeconds']:.0f} | {r['ciFit']:.4g} | "
                   f"{abs(r['ciFit'] - ref['ciFit']):.2g} | {r['A11']:.4f} | {abs(r['A11'] - ref['A11']):.2g} |\n")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    if boxes:
        ax[0].plot([r["wallSeconds"] for r in boxes], [r["ciFit"] for r in boxes], "o-", label="fiber count (box)")
        for r in boxes:
            ax[0].annotate(str(r["fibersTotal"]), (r["wallSeconds"], r["ciFit"]), fontsize=7)
        ax[1].plot([r["wallSeconds"] for r in boxes], [r["A11"] for r in boxes], "o-", label="fiber count (box)")
    if steps:
        ax[0].plot([r["wallSeconds"] for r in steps], [r["ciFit"] for r in steps], "s-", label="deltaT")
        ax[1].plot([r["wallSeconds"] for r in steps], [r["A11"] for r in steps], "s-", label="deltaT")
        for r in steps:
            ax[0].annotate(f"{r['deltaT']:.2g}", (r["wallSeconds"], r["ciFit"]), fontsize=7)
    ax[0].errorbar([r["wallSeconds"] for r in ok], [r["ciFit"] for r in ok], yerr=[r["ciStdError"] for r in ok],
                   fmt="none", ecolor="gray", capsize=2)
    for a in ax:
        a.set_xscale("log")
    finish(fig, base, [(ax[0], "wall time (s, one core)", "fitted Ci (bar: bootstrap SE)"),
                       (ax[1], "wall time (s, one core)", "A11 (mean over the last half of the strain)")])
    return md


REPORTS = {"seeds": report_seeds, "box": report_box, "friction": report_friction, "convergence": report_convergence}


def main():
    build, work_root, jobs = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), int(sys.argv[3])
    studies = sys.argv[4:] or list(STUDIES)
    for s in studies:
        if s not in STUDIES:
            sys.exit(f"shearStudies.py: error: unknown study '{s}': expected one of {', '.join(STUDIES)}")
    os.environ.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    report_only = os.environ.get("FNZ_STUDY_REPORT_ONLY") == "1"
    # One pool for every case of every study, taken round-robin over the studies so that each study
    # has results early; cases shared by two studies run once.
    per_study = {study: STUDIES[study]() for study in studies}
    queue, seen = [], set()
    for k in range(max(len(c) for c in per_study.values())):
        for study in studies:
            if k < len(per_study[study]):
                c = per_study[study][k]
                d = case_dir(c, work_root)
                if d not in seen:
                    seen.add(d)
                    queue.append(c)
    os.makedirs(work_root, exist_ok=True)
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        done = {case_dir(c, work_root): r for c, r in zip(queue, pool.map(lambda c: run(c, work_root, build, report_only), queue))}
    for study in studies:
        rows = [dict(done[case_dir(c, work_root)], name=c["name"]) for c in per_study[study]]
        base = os.path.join(HERE, "shear" + study.capitalize())
        write_csv(rows, base + ".csv")
        md = REPORTS[study](rows, base)
        cmd = f"dem/studies/runShearStudies.sh {' '.join(studies)}"
        md += (f"\nCommand: `{cmd}` (written at commit {snapshot(build)} of the build's checkout; finished cases "
               f"are reused, so older rows keep the binaries that ran them; one thread per case, "
               f"{jobs} cases at a time, nice 10, on a 2-core machine shared with other work; wall times are "
               f"fiberDEM's own (stepping + output) on one shared core).\n")
        open(base + ".md", "w").write(md)
        print(md, flush=True)


def snapshot(build):
    cache = os.path.join(build, "CMakeCache.txt")
    src = ""
    if os.path.exists(cache):
        m = re.search(r"CMAKE_HOME_DIRECTORY:INTERNAL=(.*)", open(cache).read())
        src = m.group(1) if m else ""
    for cand in (os.path.join(src, "SNAPSHOT"),):
        if os.path.exists(cand):
            return open(cand).read().strip()[:7]
    try:
        return subprocess.run(["git", "-C", src or ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
    except OSError:
        return "unknown"


if __name__ == "__main__":
    main()
