#!/usr/bin/python3
"""Box plots of an ensemble of fault-fold runs.

usage: MPLBACKEND=Agg scripts/plot_ensemble.py ENSEMBLE_DIR|ENSEMBLE.json [OUT.png]

Reads ensemble.json (written by `stratadem ensemble`, format "stratadem-ensemble-1") and draws one panel
per metric: a box plot of the members' values at each target slip (250, 500, ... m) and at each member's
last entry ("final"), with the members as dots and the mean with its 95% confidence interval (Student t)
as a red bar (a 0/1 indicator is drawn as the fraction of members instead); the last panel shows
the breach slip over the members that breached. A panel without any
value says so. Titles and units are the file's own "definitions". Default output:
figures/ensemble_boxplots.png next to ensemble.json.
"""
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402

# the metrics drawn, one panel each (their titles and units come from the file's "definitions")
PANELS = [
    "max_limb_dip_p95_deg",
    "max_tanh_limb_dip_deg",
    "max_monocline_width_m",
    "max_tanh_width_m",
    "tip_height_envelope_m",
    "top_pregrowth_offset",
    "max_syncline_width_m",
    "max_anticline_width_m",
    "growth1_t_min_ratio",
    "growth1_expansion_index",
    "widening_slope",
]
BREACH_KEYS = ["breach_slip_m", "breach_slip_snapshots_m"]


def finite(values):
    return [float(v) for v in values if v is not None and math.isfinite(float(v))]


def definition(e, path, key):
    """The file's definition of metric `key`: {"unit": ..., "description": ...}."""
    d = e.get("definitions", {}).get(key)
    if not d:
        sys.exit(f"plot_ensemble: {path}: no definition of metric '{key}' (its \"definitions\" lack it)")
    return d


def title_of(d, extra=""):
    return "\n".join(textwrap.wrap(f"{d['description']} ({d['unit']}){extra}", 50))


def draw_fraction(ax, groups, labels, title):
    """0/1 values: a bar per group with the fraction of members at 1."""
    ax.set_title(title, fontsize=8)
    pos, frac, names = [], [], []
    for k, ((vals, _), lab) in enumerate(zip(groups, labels)):
        v = finite(vals)
        if v:
            pos.append(k)
            frac.append(sum(v) / len(v))
            names.append(f"{lab}\n(n={len(v)})")
    if not pos:
        ax.text(0.5, 0.5, "no member has a value", ha="center", va="center", transform=ax.transAxes, fontsize=8,
                color="0.4")
        ax.set_xticks([])
        ax.set_yticks([])
        return
    ax.bar(pos, frac, width=0.6, color="tab:blue", alpha=0.7)
    ax.set_ylim(0, 1.05)
    ax.set_xticks(pos)
    ax.set_xticklabels(names, fontsize=7, rotation=45)
    ax.tick_params(axis="y", labelsize=7)
    ax.grid(axis="y", color="0.9")


def draw(ax, groups, labels, title):
    """groups: list of (values, stats); one box per group with data."""
    pos, data, stats, names = [], [], [], []
    for k, ((vals, st), lab) in enumerate(zip(groups, labels)):
        v = finite(vals)
        if v:
            pos.append(k)
            data.append(v)
            stats.append(st)
            names.append(lab)
    ax.set_title(title, fontsize=8)
    if not data:
        ax.text(0.5, 0.5, "no member has a value", ha="center", va="center", transform=ax.transAxes, fontsize=8,
                color="0.4")
        ax.set_xticks([])
        ax.set_yticks([])
        return
    ax.boxplot(data, positions=pos, widths=0.6, showfliers=False)
    for p, v in zip(pos, data):
        ax.plot([p] * len(v), v, "o", ms=2.5, color="0.3", alpha=0.6)
    for p, st in zip(pos, stats):
        if st.get("mean") is not None:
            ax.plot([p + 0.38], [st["mean"]], "s", ms=3, color="tab:red")
        if st.get("ci95"):
            ax.plot([p + 0.38, p + 0.38], st["ci95"], "-", lw=1.5, color="tab:red")
    ax.set_xticks(pos)
    ax.set_xticklabels(names, fontsize=7, rotation=45)
    ax.tick_params(axis="y", labelsize=7)
    ax.grid(axis="y", color="0.9")


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    path = argv[1]
    if os.path.isdir(path):
        path = os.path.join(path, "ensemble.json")
    try:
        with open(path) as f:
            e = json.load(f)
    except OSError as err:
        sys.exit(f"plot_ensemble: cannot read {path}: {err.strerror}")
    except ValueError as err:
        sys.exit(f"plot_ensemble: {path} is not JSON: {err}")
    if e.get("format") != "stratadem-ensemble-1":
        sys.exit(f"plot_ensemble: {path}: not a stratadem-ensemble-1 file")
    out = argv[2] if len(argv) > 2 else os.path.join(os.path.dirname(os.path.abspath(path)), "figures",
                                                     "ensemble_boxplots.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)

    at = e.get("at_slip", [])
    labels = [f"{a['slip_m']:g} m" for a in at] + ["final"]
    n_panels = len(PANELS) + 1
    cols = 4
    rows = (n_panels + cols - 1) // cols
    defs = {key: definition(e, path, key) for key in PANELS + BREACH_KEYS}
    fig, axes = plt.subplots(rows, cols, figsize=(4.0 * cols, 3.4 * rows), squeeze=False)
    flat = [ax for row in axes for ax in row]
    for ax, key in zip(flat, PANELS):
        groups = [(a["metrics"][key]["values"], a["metrics"][key]) if key in a["metrics"] else ([], {}) for a in at]
        fin = e.get("final", {}).get("metrics", {}).get(key)
        groups.append((fin["values"], fin) if fin else ([], {}))
        (draw_fraction if defs[key]["unit"] == "0/1" else draw)(ax, groups, labels, title_of(defs[key]))
    s = e.get("summary", {})
    groups = [(s[k]["values"], s[k]) if k in s else ([], {}) for k in BREACH_KEYS]
    frac = s.get("breached", {}).get("mean")
    title = title_of(defs[BREACH_KEYS[0]], f"; {frac * 100:.0f}% of members breached" if frac is not None else "")
    draw(flat[len(PANELS)], groups, BREACH_KEYS, title)
    for ax in flat[n_panels:]:
        ax.axis("off")
    done = e.get("members_done", 0)
    first, n = e.get("first_seed"), e.get("seeds")
    seeds = f"{first}–{first + n - 1}" if isinstance(first, int) and isinstance(n, int) and n > 1 else f"{first}"
    fig.suptitle(f"{e.get('scene_name', '?')}: {done} of {n} members"
                 f" (seeds {seeds})" + ("" if e.get("complete") else ", incomplete") +
                 "; boxes: quartiles, red: mean and 95% CI", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)
    print(out)


if __name__ == "__main__":
    main(sys.argv)
