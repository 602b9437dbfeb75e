#!/usr/bin/python3
"""How well the best-fit trishear zone matches the DEM's monocline zone, horizon by horizon (docs/trishear.md).

usage: scripts/trishear_zone.py NAME=RUN_DIR [NAME=RUN_DIR ...]

Each RUN_DIR holds metrics.json (`stratadem analyse`) and trishear.json (`stratadem trishear`, or an ensemble
member's). For every fit and every pregrowth horizon of the fitted entry that lies above the final trishear
tip and has a monocline zone (metrics.json `zone_m` = [x0, x1], the bins steeper than the dip threshold): the
trishear zone at that horizon's regional height z_ref is the x interval between the two zone edges at z_ref;
the overlap is |intersection| / |union| of the two intervals (1: the same zone, 0: disjoint) and the width
ratio is the trishear width over the DEM width. Prints one Markdown row per NAME and fitted slip: the number
of members and horizons, the median overlap and width ratio with their interquartile ranges.
"""
import json
import lzma
import os
import sys

import numpy as np


def load(path):
    for name, opener in ((path, open), (path + ".xz", lzma.open)):
        if os.path.exists(name):
            with opener(name, "rt") as f:
                return json.load(f)
    sys.exit(f"trishear_zone.py: error: {path} (or .xz) not found")


def edge_x(edge, z):
    (x0, z0), (x1, z1) = edge
    if z1 == z0 or not (min(z0, z1) <= z <= max(z0, z1)):
        return None
    return x0 + (z - z0) * (x1 - x0) / (z1 - z0)


def rows_of(run):
    metrics, tri = load(os.path.join(run, "metrics.json")), load(os.path.join(run, "trishear.json"))
    out = {}
    for fit in tri["fits"]:
        entry = min(metrics["entries"], key=lambda e: abs(e["slip_m"] - fit["slip_m"]))
        tip_z = fit["best"]["final_tip_y_m"]
        for h in entry["horizons"]:
            if h["package"] != 0 or not h.get("zone_m") or h["z_ref_m"] is None or h["z_ref_m"] <= tip_z:
                continue
            xs = [edge_x(e, h["z_ref_m"]) for e in fit["zone_edges"]]
            if None in xs:
                continue
            t0, t1 = min(xs), max(xs)
            d0, d1 = h["zone_m"]
            inter = max(0.0, min(t1, d1) - max(t0, d0))
            union = max(t1, d1) - min(t0, d0)
            out.setdefault(round(fit["target_slip_m"]), []).append(
                (inter / union if union > 0 else float("nan"), (t1 - t0) / (d1 - d0) if d1 > d0 else float("nan")))
    return out


def q(v):
    v = np.asarray([x for x in v if np.isfinite(x)])
    if not len(v):
        return "–"
    a, b, c = np.percentile(v, [25, 50, 75])
    return f"{b:.2f} ({a:.2f}–{c:.2f})"


def main(argv):
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        sys.exit("usage: trishear_zone.py NAME=RUN_DIR [NAME=RUN_DIR ...]")
    groups = {}
    for a in argv[1:]:
        name, run = a.split("=", 1)
        for slip, pairs in rows_of(run).items():
            g = groups.setdefault((name, slip), {"members": 0, "pairs": []})
            g["members"] += 1
            g["pairs"] += pairs
    print("| ensemble | slip (m) | members | horizons | overlap, median (IQR) | width ratio trishear / DEM, median (IQR) |")
    print("|---|---:|---:|---:|---|---|")
    for (name, slip), g in sorted(groups.items()):
        ov = [p[0] for p in g["pairs"]]
        wr = [p[1] for p in g["pairs"]]
        print(f"| {name} | {slip} | {g['members']} | {len(g['pairs'])} | {q(ov)} | {q(wr)} |")


if __name__ == "__main__":
    main(sys.argv)
