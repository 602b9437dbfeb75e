#!/usr/bin/python3
"""Plot the top of every pregrowth layer (its horizon) in one snapshot of a run, with the stratadem package.

    /usr/bin/python3 scripts/python/examples/plot_horizon.py RUN_DIR [--snapshot N] [--out horizons.png]

A layer's top is taken in columns two largest radii wide: the highest disc top of that layer's free
particles in each column (m). N: the snapshot number (default the last).
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import stratadem  # noqa: E402


def layer_top(snap, layer):
    """x (column centres, m) and the highest disc top (m) of `layer` in each column that holds it."""
    free = snap.free & (snap.layers == layer) & (snap.packages == 0)
    x, y, r = snap.positions[free, 0], snap.positions[free, 1], snap.radii[free]
    width = 2 * snap.radii.max()
    column = np.floor(x / width).astype(int)
    cols = np.unique(column)
    top = np.array([(y + r)[column == c].max() for c in cols])
    return (cols + 0.5) * width, top


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("run_dir")
    p.add_argument("--snapshot", type=int, default=-1, help="snapshot number (default: the last)")
    p.add_argument("--out", default="horizons.png")
    a = p.parse_args()
    run = stratadem.load_run(a.run_dir)
    if not run.snapshots:
        sys.exit(f"plot_horizon.py: no snapshots in {a.run_dir}")
    snap = run.snapshots[a.snapshot]
    fig, ax = plt.subplots(figsize=(10, 4))
    layers = np.unique(snap.layers[snap.free & (snap.packages == 0)])
    for layer in layers:
        x, top = layer_top(snap, layer)
        ax.plot(x / 1000, top / 1000, lw=1, color="C3" if layer % 4 >= 2 else "C1")
    ax.set_xlabel("x (km)")
    ax.set_ylabel("top of layer (km)")
    ax.set_aspect("equal")
    ax.set_title(f"{snap.provenance.get('scene', '')}: tops of the {len(layers)} pregrowth layers, {snap.label}")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(a.out)


if __name__ == "__main__":
    main()
