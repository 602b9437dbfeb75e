#!/usr/bin/python3
"""Figure of the faults of a run's pregrowth cover or growth strata (`stratadem cover-faults RUN_DIR [--growth]`).

usage: scripts/plot_cover_faults.py COVER_FAULTS_JSON OUT_PNG     (cover_faults.json or growth_faults.json)

One panel per measured snapshot, in the canonical frame (hanging wall on the right): the snapshot's pregrowth
elements as dots in two alternating greys by layer, growth elements in pale green; each fault trace of the
file (docs/metrics.md, "Cover faults": the centres of the strained runs of the incremental strain of its
"strata" since `from_slip_m`, linked upward) as a line, synthetic (dipping towards the hanging wall, like the
basement fault) red, antithetic blue, labelled with its dip in degrees; the basement fault dashed. Prints the
file written.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOUR = {"synthetic": "tab:red", "antithetic": "tab:blue"}


def fail(msg):
    print(f"plot_cover_faults.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def elements(path, mirror, width):
    try:
        with h5py.File(path, "r") as f:
            p = f["particles"]
            pos = np.asarray(p["position"])[:, :2]
            layer, package, body = (np.asarray(p[k]) for k in ("layer", "package", "body"))
            r = np.asarray(p["radius"])
    except (OSError, KeyError) as err:
        fail(f"cannot read the snapshot '{path}': {err}")
    free = body < 0
    x = width - pos[:, 0] if mirror else pos[:, 0]
    return x[free], pos[free, 1], layer[free], package[free], float(np.median(r[free])) if free.any() else 1.0


def panel(ax, snap, doc):
    g = doc["geometry"]
    mirror = g["x_frame"] != "as in the run"
    x, y, layer, package, r = elements(os.path.join(doc["run_dir"], snap["file"]), mirror, g["width_m"])
    pre = package == 0
    dot = 0.5 * (r / 8.0) ** 2  # points^2: about the discs' size at every resolution
    ax.scatter(x[pre] / 1e3, y[pre] / 1e3, s=dot, c=np.where(layer[pre] % 2 == 0, "0.62", "0.80"), lw=0,
               rasterized=True)
    ax.scatter(x[~pre] / 1e3, y[~pre] / 1e3, s=dot, c="#bfe0b0", lw=0, rasterized=True)
    tip, dip = g["tip_x_m"], math.radians(g["dip_deg"])
    slip = snap["slip_m"]
    # the basement fault's up-dip line from its tip (canonical frame: it rises towards the footwall, -x)
    top = g["height_m"]
    ax.plot([tip / 1e3, (tip - top / math.tan(dip)) / 1e3], [0, top / 1e3], "k--", lw=0.6)
    for t in snap["traces"]:
        c = COLOUR[t["sense"]]
        ax.plot(np.array(t["x_m"]) / 1e3, np.array(t["y_m"]) / 1e3, "-", color=c, lw=1.6)
        ax.annotate(f"{t['dip_deg']:.0f}°", (t["x_top_m"] / 1e3, t["y_top_m"] / 1e3), color=c, fontsize=7,
                    xytext=(2, 2), textcoords="offset points")
    s = snap["summary"]
    ax.set_title(f"slip {slip:.0f} m (strain since {snap['from_slip_m']:.0f} m): {s['synthetic']} synthetic, "
                 f"{s['antithetic']} antithetic, {s['reaching_top']} reach the top", fontsize=8)
    ax.set_xlim(0, g["width_m"] / 1e3)
    ax.set_ylim(-0.1, g["height_m"] / 1e3 * 1.08)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)


def main(argv):
    if len(argv) != 3:
        fail("usage: plot_cover_faults.py COVER_FAULTS_JSON OUT_PNG")
    try:
        with open(argv[1]) as f:
            doc = json.load(f)
    except (OSError, ValueError) as err:
        fail(f"cannot read '{argv[1]}': {err}")
    if doc.get("format") != "stratadem-cover-faults-1":
        fail(f"'{argv[1]}' is not a cover-faults file (format stratadem-cover-faults-1)")
    snaps = doc["snapshots"]
    if not snaps:
        fail(f"'{argv[1]}' has no measured snapshot")
    cols = 2 if len(snaps) > 1 else 1
    rows = (len(snaps) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(7.0 * cols, 3.6 * rows), squeeze=False)
    for ax, snap in zip(axes.flat, snaps):
        panel(ax, snap, doc)
    for ax in list(axes.flat)[len(snaps):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("x (km), hanging wall on the right", fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("y (km)", fontsize=8)
    strata = doc.get("strata", "pregrowth")  # files from before the growth option have the pregrowth's
    fig.suptitle(f"{doc['scene']}: faults from the incremental strain of the {strata} strata "
                 f"(red synthetic, blue antithetic, dip in degrees; dashed: the basement fault's up-dip line)", fontsize=9)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(argv[2])), exist_ok=True)
    tmp = argv[2] + ".tmp.png"
    fig.savefig(tmp, dpi=150)
    os.replace(tmp, argv[2])
    print(argv[2])


if __name__ == "__main__":
    main(sys.argv)
