#!/usr/bin/python3
"""Error against wall time of an error-vs-time study (log-log).

usage: MPLBACKEND=Agg scripts/plot_error_time.py ERROR-VS-TIME.json [OUT.png]

Reads error-vs-time.json (written by `stratadem study error-vs-time`, format "stratadem-error-vs-time-1").
One panel per scored metric at the largest compared slip and per scored summary metric (at most 15):
|level mean - reference mean| against the level's mean wall time per member, each level a labelled
point, the allowance (the reference's noise floor) as a dashed line; a zero error is drawn at the
bottom edge as an open marker. The last panel: each level's score (median of |error| / allowance, 1 =
the noise floor). Default output: figures/error_vs_time.png next to the json.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def tidy(ax, ys, xs):
    """Small tick labels without minor labels; limits that show every point and the dashed floor."""
    ax.tick_params(which="both", labelsize=6)
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())
    ys = [y for y in ys if finite(y) and y > 0]
    xs = [x for x in xs if finite(x) and x > 0]
    if ys:
        ax.set_ylim(min(ys) / 1.6, max(ys) * 1.6)
    if xs:
        ax.set_xlim(min(xs) / 1.5, max(xs) * 1.5)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(path) or ".", "figures", "error_vs_time.png")
    with open(path) as f:
        c = json.load(f)
    levels = c["levels"]
    ref = next(i for i, lv in enumerate(levels) if lv.get("reference"))
    walls = [lv.get("mean_wall_s") for lv in levels]
    slips = [r["slip_m"] for r in c["rows"] if r.get("scored") and not isinstance(r["slip_m"], str)]
    last = max(slips) if slips else None
    rows = [r for r in c["rows"] if r.get("scored") and (r["slip_m"] == last or isinstance(r["slip_m"], str))][:15]
    n = len(rows) + 1
    cols = min(4, n)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(3.6 * cols, 2.9 * nrows), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, r in enumerate(rows):
        ax = axes[k // cols][k % cols]
        errs = [abs(e["error"]) if finite(e.get("error")) else None for e in r["levels"]]
        pos = [e for i, e in enumerate(errs) if i != ref and finite(e) and e > 0]
        floor = r["allowance"]
        lo = min(pos + [floor]) / 3 if pos or finite(floor) else 1e-3
        for i, lv in enumerate(levels):
            if i == ref or not finite(walls[i]) or errs[i] is None:
                continue
            col = colours[i % len(colours)]
            if errs[i] > 0:
                ax.loglog(walls[i], errs[i], "o", color=col)
            else:
                ax.loglog(walls[i], lo, "o", mfc="none", color=col)
            ax.annotate(lv["name"], (walls[i], max(errs[i], lo)), fontsize=6, xytext=(3, 3), textcoords="offset points")
        if finite(floor):
            ax.axhline(floor, ls="--", color="grey", lw=1)
        if finite(walls[ref]):
            ax.axvline(walls[ref], ls=":", color="black", lw=1)
        where = r["slip_m"] if isinstance(r["slip_m"], str) else "at %g m" % r["slip_m"]
        ax.set_title("%s (%s)\n%s" % (r["metric"], r["unit"], where), fontsize=7)
        ax.set_xlabel("mean wall time per member (s)", fontsize=7)
        ax.set_ylabel("|error| (%s)" % r["unit"], fontsize=7)
        tidy(ax, [e for i, e in enumerate(errs) if i != ref and finite(e) and e > 0] + [lo, floor], walls)
    ax = axes[(n - 1) // cols][(n - 1) % cols]
    for i, lv in enumerate(levels):
        s = lv.get("score")
        if i == ref or not finite(walls[i]) or not finite(s):
            continue
        ax.loglog(walls[i], max(s, 1e-3), "s", color=colours[i % len(colours)])
        ax.annotate(lv["name"], (walls[i], max(s, 1e-3)), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.axhline(1.0, ls="--", color="grey", lw=1)
    if finite(walls[ref]):
        ax.axvline(walls[ref], ls=":", color="black", lw=1)
    ax.set_title("score: median |error| / allowance\n(dashed: noise floor; dotted: reference's time)", fontsize=7)
    ax.set_xlabel("mean wall time per member (s)", fontsize=7)
    tidy(ax, [lv.get("score") for i, lv in enumerate(levels) if i != ref] + [1.0], walls)
    for k in range(n, nrows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle("error vs wall time: %s, reference %s; recommended %s"
                 % (c.get("scene_name", "?"), c["reference"], c["recommendation"]["level"]), fontsize=9)
    fig.tight_layout()
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
