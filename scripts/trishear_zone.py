#!/usr/bin/python3
"""How well the best-fit trishear zone matches a zone of the DEM, horizon by horizon (docs/trishear.md).

usage: scripts/trishear_zone.py [--against monocline|slip|up-dip|down-dip] NAME=RUN_DIR [NAME=RUN_DIR ...]

Each RUN_DIR holds trishear.json (`stratadem trishear`, or an ensemble member's) and, for the DEM's zones,
metrics.json (`stratadem analyse`; --against monocline, the default) or interface_slip.json (`stratadem
interface-slip`; --against slip, up-dip, down-dip). The DEM's zone at a height is, with `monocline`, each
pregrowth horizon's monocline zone of the fitted entry (metrics.json `zone_m` = [x0, x1], the bins steeper
than the dip threshold) at its regional height z_ref; with `slip`, each interface's slip zone at the snapshot
nearest the fit's slip (interface_slip.json `zone`: [x0_m, x1_m], the envelope of the bins whose cumulative
interface slip reaches the threshold) at the interface's z_ref; `up-dip` and `down-dip` the same of one sense
(`up_dip_zone`: the flexural-slip sense on the limb, the upper layer towards the footwall; `down_dip_zone`). Only heights above the final trishear tip count. The trishear zone at z_ref is the x
interval between the two zone edges there; the overlap is |intersection| / |union| of the two intervals (1: the
same zone, 0: disjoint) and the width ratio is the trishear width over the DEM width. Prints one Markdown row
per NAME and fitted slip: the number of members and heights, the median overlap and width ratio with their
interquartile ranges.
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


def monocline_zones(run, fit):
    """(z_ref, x0, x1) of each pregrowth horizon's monocline zone at the metrics entry nearest the fit's slip."""
    metrics = load(os.path.join(run, "metrics.json"))
    entry = min(metrics["entries"], key=lambda e: abs(e["slip_m"] - fit["slip_m"]))
    return [(h["z_ref_m"], *h["zone_m"]) for h in entry["horizons"]
            if h["package"] == 0 and h.get("zone_m") and h["z_ref_m"] is not None]


def slip_zones(field):
    """(z_ref, x0, x1) of each interface's slip zone `field` at the interface-slip snapshot nearest the fit's slip."""
    def zones(run, fit):
        doc = load(os.path.join(run, "interface_slip.json"))
        snap = min(doc["snapshots"], key=lambda s: abs(s["slip_m"] - fit["slip_m"]))
        return [(i["z_ref_m"], i[field]["x0_m"], i[field]["x1_m"]) for i in snap["interfaces"]
                if i.get(field) and i["z_ref_m"] is not None]
    return zones


AGAINST = {"monocline": (monocline_zones, "monocline zone"),
           "slip": (slip_zones("zone"), "interface-slip zone"),
           "up-dip": (slip_zones("up_dip_zone"), "up-dip interface-slip zone"),
           "down-dip": (slip_zones("down_dip_zone"), "down-dip interface-slip zone")}


def rows_of(run, zones_of):
    tri = load(os.path.join(run, "trishear.json"))
    out = {}
    for fit in tri["fits"]:
        tip_z = fit["best"]["final_tip_y_m"]
        for z_ref, d0, d1 in zones_of(run, fit):
            if z_ref <= tip_z:
                continue
            xs = [edge_x(e, z_ref) for e in fit["zone_edges"]]
            if None in xs:
                continue
            t0, t1 = min(xs), max(xs)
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
    args = argv[1:]
    against = "monocline"
    if args[:1] == ["--against"]:
        if len(args) < 2 or args[1] not in AGAINST:
            sys.exit("trishear_zone.py: error: --against takes one of " + ", ".join(AGAINST))
        against = args[1]
        args = args[2:]
    if not args or any("=" not in a for a in args):
        sys.exit("usage: trishear_zone.py [--against " + "|".join(AGAINST) + "] NAME=RUN_DIR [NAME=RUN_DIR ...]")
    zones_of, what = AGAINST[against]
    groups = {}
    for a in args:
        name, run = a.split("=", 1)
        for slip, pairs in rows_of(run, zones_of).items():
            g = groups.setdefault((name, slip), {"members": 0, "pairs": []})
            g["members"] += 1
            g["pairs"] += pairs
    print(f"| ensemble | slip (m) | members | heights | overlap with the {what}, median (IQR) | "
          "width ratio trishear / DEM, median (IQR) |")
    print("|---|---:|---:|---:|---|---|")
    for (name, slip), g in sorted(groups.items()):
        ov = [p[0] for p in g["pairs"]]
        wr = [p[1] for p in g["pairs"]]
        print(f"| {name} | {slip} | {g['members']} | {len(g['pairs'])} | {q(ov)} | {q(wr)} |")


if __name__ == "__main__":
    main(sys.argv)
