#!/usr/bin/python3
"""Draw a window of particle snapshots with the top pregrowth layer highlighted, to judge breaching by eye.

usage: scripts/plot_top_layer.py [--box X0,X1,Y0,Y1] [--layer L] [--label TEXT ...] [--broken-bonds] --out OUT.png FILE.h5 [FILE.h5 ...]

Each FILE is a snapshot or frame written by `stratadem run` (RUN_DIR/snapshots/snap_NNNN.h5 or
RUN_DIR/frames/frame_NNNN.h5); one panel per file, stacked top to bottom, every disc drawn to scale:
  - pregrowth layers in two alternating colours, the top pregrowth layer in blue;
  - growth packages in green (package 1) and olive (later packages); kinematic basement discs in grey.
--box: the window in m (x0,x1,y0,y1; default: the whole section; write --box=-100,... when x0 < 0). --layer: the layer to highlight
(default: `top_pregrowth_layer` of the run's metrics.json entry at the same slip, with the sliver layers
merged into it (docs/metrics.md, horizons step 3); without metrics.json, the highest layer of package 0).
--label: a title prefix, once for every panel or once per FILE, in order. --broken-bonds: draw each broken bond
between two free pregrowth elements as a black segment between their centres (the map behind the
broken-bond band of docs/metrics.md; the title gives how many of the pregrowth bonds are broken).
A breach (docs/metrics.md, "Breaching") is a blue layer torn into a footwall and a hanging-wall piece
with a step between them; a blue layer that stays connected down a steep limb is a drape.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402

PREGROWTH = ("#f2d06b", "#c9503a")
TOP = "tab:blue"
GROWTH = ("tab:green", "tab:olive")
BASEMENT = "0.55"


def fail(msg):
    print(f"plot_top_layer.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read(path):
    try:
        with h5py.File(path, "r") as f:
            p = f["particles"]
            return {
                "pos": np.asarray(p["position"])[:, :2],
                "r": np.asarray(p["radius"]),
                "layer": np.asarray(p["layer"]),
                "package": np.asarray(p["package"]),
                "body": np.asarray(p["body"]),
                "slip": float(f.attrs["slip"]),
                "id": np.asarray(p["id"]) if "id" in p else np.arange(len(p["radius"])),
                "bonds": (np.asarray(f["bonds/a"]), np.asarray(f["bonds/b"]), np.asarray(f["bonds/broken"]))
                if "bonds" in f else None,
            }
    except (OSError, KeyError) as err:
        fail(f"'{path}' is not a stratadem snapshot or frame (particles/position, radius, layer, package, "
             f"body and the attribute slip): {err}")


def top_layer_from_metrics(path, slip):
    """[top_pregrowth_layer, its merged sliver layers...] of the metrics.json entry at this slip (within
    1 mm), or None."""
    run_dir = os.path.dirname(os.path.dirname(os.path.abspath(path)))
    metrics = os.path.join(run_dir, "metrics.json")
    if not os.path.isfile(metrics):
        return None
    with open(metrics) as f:
        entries = json.load(f).get("entries", [])
    for e in entries:
        if abs(e.get("slip_m", -1e30) - slip) < 1e-3:
            top = e.get("top_pregrowth_layer")
            for h in e.get("horizons", []):
                if h.get("layer") == top:
                    return [top] + list(h.get("merged_layers", []))
            return [top]
    return None


def colours(s, top):
    free = s["body"] < 0
    pre = s["package"] == 0
    c = np.where(s["layer"] % 2 == 0, PREGROWTH[0], PREGROWTH[1]).astype(object)
    c[~pre] = np.where(s["package"][~pre] == 1, GROWTH[0], GROWTH[1])
    c[pre & np.isin(s["layer"], list(top))] = TOP
    c[~free] = BASEMENT
    return c


def broken_pregrowth_bonds(s):
    """(segments [[x_a, y_a], [x_b, y_b]] of the broken bonds between free pregrowth elements, count of
    all bonds between them)."""
    if s["bonds"] is None:
        return np.zeros((0, 2, 2)), 0
    a, b, broken = s["bonds"]
    slot = {int(v): k for k, v in enumerate(s["id"])}
    pre = (s["package"] == 0) & (s["body"] < 0)
    ia = np.array([slot.get(int(v), -1) for v in a], dtype=int)
    ib = np.array([slot.get(int(v), -1) for v in b], dtype=int)
    ok = (ia >= 0) & (ib >= 0)
    ok[ok] = pre[ia[ok]] & pre[ib[ok]]
    sel = ok & (broken != 0)
    return np.stack([s["pos"][ia[sel]], s["pos"][ib[sel]]], axis=1), int(ok.sum())


def parse_box(text):
    try:
        box = [float(v) for v in text.split(",")]
    except ValueError:
        box = []
    if len(box) != 4 or not (box[0] < box[1] and box[2] < box[3]):
        fail(f"--box '{text}': expected X0,X1,Y0,Y1 in m with X0 < X1 and Y0 < Y1")
    return box


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--box")
    ap.add_argument("--layer", type=int)
    ap.add_argument("--label", action="append", default=[])
    ap.add_argument("--broken-bonds", action="store_true")
    a = ap.parse_args(argv)
    box = parse_box(a.box) if a.box else None
    if len(a.label) not in (0, 1, len(a.files)):
        fail(f"{len(a.label)} --label for {len(a.files)} files: give one for all or one per file")
    labels = a.label * len(a.files) if len(a.label) == 1 else (a.label or [""] * len(a.files))
    snaps = []
    for path in a.files:
        if not os.path.isfile(path):
            fail(f"'{path}' does not exist")
        snaps.append((path, read(path)))
    if box is None:
        lo = np.min([s["pos"].min(axis=0) - s["r"].max() for _, s in snaps], axis=0)
        hi = np.max([s["pos"].max(axis=0) + s["r"].max() for _, s in snaps], axis=0)
        box = [lo[0], hi[0], lo[1], hi[1]]
    width = 10.0
    height = width * (box[3] - box[2]) / (box[1] - box[0])
    fig, axes = plt.subplots(len(snaps), 1, figsize=(width, (height + 0.5) * len(snaps)), squeeze=False)
    for ax, (path, s), label in zip(axes[:, 0], snaps, labels):
        top = [a.layer] if a.layer is not None else top_layer_from_metrics(path, s["slip"])
        if top is None:
            pre = s["layer"][(s["package"] == 0) & (s["body"] < 0)]
            top = [int(pre.max())] if pre.size else []
        pad = s["r"].max()
        m = ((s["pos"][:, 0] > box[0] - pad) & (s["pos"][:, 0] < box[1] + pad) &
             (s["pos"][:, 1] > box[2] - pad) & (s["pos"][:, 1] < box[3] + pad))
        d = 2.0 * s["r"][m]
        ax.add_collection(EllipseCollection(d, d, 0.0, units="xy", offsets=s["pos"][m], offset_transform=ax.transData,
                                            facecolors=list(colours(s, top)[m]), edgecolors="k", linewidths=0.2))
        bonds_note = ""
        if a.broken_bonds:
            segments, total = broken_pregrowth_bonds(s)
            ax.add_collection(LineCollection(segments, colors="k", linewidths=1.2))
            bonds_note = f"; {len(segments)} of {total} pregrowth bonds broken, in black"
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
        ax.set_aspect("equal")
        title = f"{label + ': ' if label else ''}slip {s['slip']:.0f} m (top pregrowth layer {', '.join(map(str, top))} in blue{bonds_note})"
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.tight_layout()
    tmp = a.out + ".tmp.png"
    fig.savefig(tmp, dpi=80)
    os.replace(tmp, a.out)
    print(a.out)


if __name__ == "__main__":
    main(sys.argv[1:])
