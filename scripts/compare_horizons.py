#!/usr/bin/python3
"""Compare pregrowth horizons of fault-fold runs at their final snapshot.

usage: scripts/compare_horizons.py RUN_DIR_A RUN_DIR_B [RUN_DIR_C ...]

For each run, every pregrowth layer boundary is traced as z(x) = median top (y + r) of that layer's
discs in 2*r_max-wide bins (SCIENCE.md §8); prints, for each run against the first, the RMS and the
maximum difference of the horizons (m) over the bins both runs fill, and the limb dip (the largest
|dz/dx| over 3 bins, degrees) of the top and middle horizons. Light analysis for issue notes; the
metrics proper live in repro/.
"""
import glob
import os
import sys

import h5py
import numpy as np


def final_snapshot(run):
    files = sorted(glob.glob(os.path.join(run, "snapshots", "snap_*.h5")))
    if not files:
        sys.exit(f"{run}: no snapshots")
    return files[-1]


def horizons(path):
    with h5py.File(path, "r") as f:
        p = f["particles"]
        xy = p["position"][:, :2]
        r = p["radius"][:]
        layer = p["layer"][:]
        package = p["package"][:]
        body = p["body"][:]
        slip = float(f.attrs["slip"])
    free = (body < 0) & (package == 0)
    w = 2.0 * r[free].max()
    edges = np.arange(xy[free, 0].min(), xy[free, 0].max() + w, w)
    out = {}
    for k in np.unique(layer[free]):
        sel = free & (layer == k)
        top = xy[sel, 1] + r[sel]
        idx = np.digitize(xy[sel, 0], edges)
        z = np.full(len(edges) + 1, np.nan)
        for b in np.unique(idx):
            if (idx == b).sum() >= 2:
                z[b] = np.median(top[idx == b])
        out[int(k)] = z
    return out, w, slip


def limb_dip(z, w):
    dz = (z[3:] - z[:-3]) / (3 * w)
    return float(np.degrees(np.arctan(np.nanmax(np.abs(dz))))) if np.isfinite(dz).any() else float("nan")


def main(runs):
    base, w, slip = horizons(final_snapshot(runs[0]))
    layers = sorted(base)
    top, mid = layers[-1], layers[len(layers) // 2]
    print(f"reference {runs[0]} (slip {slip:.0f} m, bins {w:.1f} m)")
    print(f"  limb dip: top horizon {limb_dip(base[top], w):.1f} deg, middle {limb_dip(base[mid], w):.1f} deg")
    for run in runs[1:]:
        other, _, s = horizons(final_snapshot(run))
        diffs = []
        for k in layers:
            if k in other:
                n = min(len(base[k]), len(other[k]))
                d = base[k][:n] - other[k][:n]
                diffs.append(d[np.isfinite(d)])
        d = np.concatenate(diffs)
        print(f"{run} (slip {s:.0f} m): horizon difference RMS {np.sqrt(np.mean(d * d)):.1f} m, max {np.abs(d).max():.1f} m;"
              f" limb dip top {limb_dip(other[top], w):.1f} deg, middle {limb_dip(other[mid], w):.1f} deg")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1:])
