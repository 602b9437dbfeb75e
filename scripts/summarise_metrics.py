#!/usr/bin/python3
"""Markdown table of the headline metrics of analysed fault-fold runs (their metrics.json).

usage: scripts/summarise_metrics.py RUN_DIR [RUN_DIR ...]   (run `stratadem analyse RUN_DIR` first)
"""
import json
import os
import sys


def fmt(v, unit="", digits=0):
    return "–" if v is None else f"{v:.{digits}f}{unit}"


def tanh_dips(at):
    dips = [h["tanh_fit"]["limb_dip_deg"] for h in at.get("pregrowth", [])
            if not h.get("offset") and h.get("tanh_fit", {}).get("significant")]
    return f"{dips[0]:.0f}→{dips[-1]:.0f}°" if dips else "–"


def growth(final, package, key):
    for g in final.get("growth", []):
        if g.get("package") == package:
            return g.get(key)
    return None


def row(run):
    with open(os.path.join(run, "metrics.json")) as f:
        m = json.load(f)
    s = m["summary"]
    a250, a750, fin = s.get("at_250m", {}), s.get("at_750m", {}), s.get("final", {})
    w250 = a250.get("widening_fit", {}).get("slope")
    w750 = a750.get("widening_fit", {}).get("slope")
    syn = s.get("max_syncline_width_after_breach_m")
    anti = s.get("max_anticline_width_after_breach_m")
    return (f"| {os.path.basename(run.rstrip('/'))} | {fmt(s.get('breach_slip_m'), ' m')} | "
            f"{fmt(a250.get('max_limb_dip_p95_deg'), '°')} | {tanh_dips(a250)} | {fmt(a750.get('max_limb_dip_p95_deg'), '°')} | "
            f"{fmt(w250, '', 2)} / {fmt(w750, '', 2)} | {fmt(syn and syn / 1000, ' km', 2)} / {fmt(anti and anti / 1000, ' km', 2)} | "
            f"{fmt(growth(fin, 1, 't_min_ratio'), '', 2)} | {fmt(growth(fin, 2, 't_max_ratio'), '', 2)} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| run | breach slip | limb dip p95 at 250 m | tanh limb dips at 250 m (base→top) | limb dip p95 at 750 m |"
          " widening slope 250 / 750 m | HW syncline / FW anticline (max after breach) | early growth T_min/T_ff | late growth T_max/T_ff |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in sys.argv[1:]:
        print(row(r))
