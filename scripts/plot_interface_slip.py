#!/usr/bin/python3
"""Figure of the slip on a run's pregrowth layer interfaces (written by `stratadem interface-slip RUN_DIR`).

usage: scripts/plot_interface_slip.py INTERFACE_SLIP_JSON OUT_PNG [--trishear TRISHEAR_JSON]

One panel per snapshot after the first, in the canonical frame (hanging wall on the right): for every interface
of two pregrowth layers (at its regional height z_ref, the y axis), the cumulative slip since slip 0 in each x
bin as colour (docs/metrics.md, "Interface slip": positive = the upper layer moved towards +x, the hanging
wall, relative to the lower one); each interface's slip zone as a black bar (from the first to the last bin whose
|slip| reaches the zone threshold, within the window around the fault); the basement fault and its up-dip line (grey). With --trishear, the zone of
the best-fit trishear model of the snapshot's slip (a fit within 12.5 m of it) as two dashed lines from its
final tip. Prints the file written.
"""
import json
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trishear_zone import load  # noqa: E402


def fail(msg):
    print(f"plot_interface_slip.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def panel(ax, snap, doc, fits, vmax):
    bw = doc["options"]["bin_width_m"]
    g = doc["geometry"]
    ifs = snap["interfaces"]
    if not ifs:
        ax.set_title(f"slip {snap['slip_m']:.0f} m: no interface measured")
        return None
    z = np.array([i["z_ref_m"] for i in ifs], float)
    # each interface a horizontal strip reaching halfway to its neighbours
    edges = np.concatenate(([z[0] - (z[1] - z[0]) / 2 if len(z) > 1 else z[0] - 50],
                            (z[1:] + z[:-1]) / 2,
                            [z[-1] + (z[-1] - z[-2]) / 2 if len(z) > 1 else z[0] + 50]))
    s = np.array([[np.nan if v is None else v for v in i["slip_m"]] for i in ifs], float)
    xe = np.arange(s.shape[1] + 1) * bw
    im = ax.pcolormesh(xe / 1000, edges / 1000, s, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="flat")
    for k, i in enumerate(ifs):
        if i["zone"]:
            ax.plot([i["zone"]["x0_m"] / 1000, i["zone"]["x1_m"] / 1000], [z[k] / 1000] * 2, "k-", lw=1.2)
    tip, cot = g["tip_x_m"], 1 / np.tan(np.radians(g["dip_deg"]))
    top = g["height_m"]
    ax.plot([(tip + 400 * cot) / 1000, tip / 1000], [-0.4, 0], color="0.3", lw=2)
    ax.plot([tip / 1000, (tip - top * cot) / 1000], [0, top / 1000], color="0.5", lw=1, ls=":")
    for fit in fits:
        if abs(fit["slip_m"] - snap["slip_m"]) <= 12.5:
            for (x0, z0), (x1, z1) in fit["zone_edges"]:
                ax.plot([x0 / 1000, x1 / 1000], [z0 / 1000, z1 / 1000], "k--", lw=1)
    ax.set_xlim(0, g["width_m"] / 1000)
    ax.set_ylim(-0.4, top / 1000)
    ax.set_ylabel("interface height z_ref (km)")
    ax.set_title(f"slip {snap['slip_m']:.0f} m", fontsize=10)
    return im


def main(argv):
    args = argv[1:]
    tri = None
    if "--trishear" in args:
        k = args.index("--trishear")
        if k + 1 >= len(args):
            fail("--trishear needs a file")
        tri = args[k + 1]
        del args[k:k + 2]
    if len(args) != 2:
        fail("usage: plot_interface_slip.py INTERFACE_SLIP_JSON OUT_PNG [--trishear TRISHEAR_JSON]")
    doc = load(args[0])
    if doc.get("format") != "stratadem-interface-slip-1":
        fail(f"{args[0]}: not an interface-slip file (format stratadem-interface-slip-1)")
    fits = load(tri)["fits"] if tri else []
    snaps = [s for s in doc["snapshots"] if s["slip_m"] > 0.5]
    if not snaps:
        fail(f"{args[0]}: no snapshot after slip 0")
    vals = [abs(v) for s in snaps for i in s["interfaces"] for v in i["slip_m"] if v is not None]
    vmax = max(1.0, float(np.percentile(vals, 98))) if vals else 1.0
    cols = 2 if len(snaps) > 3 else 1
    rows = (len(snaps) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(7.2 * cols, 3.4 * rows + 1.1), squeeze=False, sharex=True)
    im = None
    for ax, snap in zip(axes.flat, snaps):
        im = panel(ax, snap, doc, fits, vmax) or im
    for ax in list(axes.flat)[len(snaps):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("x (km; hanging wall on the right)")
    lines = [f"{doc['scene']}: cumulative slip on the pregrowth layer interfaces since slip 0",
             "colour: slip (m), + = upper layer towards the hanging wall, - = towards the footwall (up-dip)",
             "black: slip zone (first to last bin with |slip| >= threshold, within "
             f"{doc['options']['zone_window_m']:.0f} m of the fault line)",
             "grey: basement fault, its up-dip line dotted" + ("; dashed: best-fit trishear zone" if fits else "")]
    fig.suptitle("\n".join(lines), fontsize=9)
    if im is not None:
        fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.8, label="cumulative interface slip (m)")
    os.makedirs(os.path.dirname(os.path.abspath(args[1])), exist_ok=True)
    fig.savefig(args[1], dpi=110)
    print(args[1])


if __name__ == "__main__":
    main(sys.argv)
