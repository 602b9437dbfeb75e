#!/usr/bin/python3
"""Plot the structural metrics of a run against slip.

usage: MPLBACKEND=Agg scripts/plot_metrics.py RUN_DIR [OUT.png]

Reads RUN_DIR/metrics.json (written by `stratadem analyse RUN_DIR`, docs/metrics.md) and draws three
panels against fault slip into RUN_DIR/figures/metrics.png (or OUT.png):
  1. limb dip: 95th-percentile |theta - theta_r| of the lowest, middle and top pregrowth horizons and the
     maximum over all pregrowth horizons; dashed: the tanh-model limb dip of the same horizons
     (continuous horizons with a significant fit only); grey band: the noise floor (slip-0 value);
  2. monocline width at the threshold (zone widths, points) and tanh-model widths (lines) of the same horizons;
  3. fault-tip height from horizon continuity (contiguous from the basement), its running maximum and the
     highest offset horizon; the breach slip as a vertical line on every panel. (The strain-band tip in
     metrics.json is left out: at coarse resolution it is noise.)
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402


def val(v):
    return float("nan") if v is None else float(v)


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    run = argv[1]
    path = os.path.join(run, "metrics.json")
    try:
        with open(path) as f:
            m = json.load(f)
    except OSError as err:
        sys.exit(f"plot_metrics: cannot read {path}: {err.strerror}")
    entries = m["entries"]
    if not entries:
        sys.exit(f"plot_metrics: {path} has no entries")
    out = argv[2] if len(argv) > 2 else os.path.join(run, "figures", "metrics.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)

    slips = [e["slip_m"] for e in entries]
    pre_layers = sorted({h["layer"] for e in entries for h in e["horizons"] if h["package"] == 0})
    picks = []
    if pre_layers:
        picks = sorted({pre_layers[0], pre_layers[len(pre_layers) // 2], pre_layers[-1]})

    def series(layer, key, sub=None):
        ys = []
        for e in entries:
            h = next((h for h in e["horizons"] if h["layer"] == layer), None)
            if h is None:
                ys.append(float("nan"))
            elif sub is not None:  # tanh-fit values: only where the fit is a significant monocline
                ok = h.get(key) and h[key].get("significant", True)
                ys.append(val(h[key][sub]) if ok else float("nan"))
            else:
                ys.append(val(h.get(key)))
        return ys

    def z_ref(layer):
        zs = [val(h["z_ref_m"]) for e in entries for h in e["horizons"] if h["layer"] == layer]
        zs = [z for z in zs if not math.isnan(z)]
        return zs[0] if zs else float("nan")

    fig, ax = plt.subplots(3, 1, figsize=(9, 11), sharex=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    summary = m.get("summary", {})
    threshold = m.get("options", {}).get("threshold_deg", 3.0)

    # 1. limb dip
    noise = summary.get("noise_floor") or {}
    if noise.get("median_limb_dip_p95_deg") is not None:
        ax[0].axhspan(0, noise["median_limb_dip_p95_deg"], color="0.9", label="noise floor (slip 0, median p95)")
    for k, layer in enumerate(picks):
        c = colours[k % len(colours)]
        ax[0].plot(slips, series(layer, "limb_dip_p95_deg"), "-o", ms=3, color=c,
                   label=f"layer {layer} (z {z_ref(layer):.0f} m): p95")
        ax[0].plot(slips, series(layer, "tanh_fit", "limb_dip_deg"), "--", color=c, label=f"layer {layer}: tanh fit")
    best = []
    for e in entries:
        v = [val(h["limb_dip_p95_deg"]) for h in e["horizons"] if h["package"] == 0]
        v = [x for x in v if not math.isnan(x)]
        best.append(max(v) if v else float("nan"))
    ax[0].plot(slips, best, "-", color="k", lw=1.5, label="max over pregrowth (p95)")
    ax[0].set_ylabel("limb dip |θ − θr| (°)")
    ax[0].legend(fontsize=7, ncol=2)
    ax[0].grid(alpha=0.3)

    # 2. monocline width
    for k, layer in enumerate(picks):
        c = colours[k % len(colours)]
        ax[1].plot(slips, series(layer, "width_m"), "o", ms=3, color=c, label=f"layer {layer}: zone width")
        ax[1].plot(slips, series(layer, "tanh_fit", "width_m"), "-", color=c, label=f"layer {layer}: tanh-fit width")
    ax[1].set_ylabel(f"monocline width at {threshold:g}° (m)")
    ax[1].legend(fontsize=7, ncol=2)
    ax[1].grid(alpha=0.3)

    # 3. tip height
    ax[2].plot(slips, [val(e["tip_height_m"]) for e in entries], "-o", ms=3, label="tip (contiguous offset horizons)")
    ax[2].plot(slips, [val(e.get("tip_height_envelope_m")) for e in entries], "-", lw=2, label="running maximum")
    ax[2].plot(slips, [val(e.get("highest_offset_height_m")) for e in entries], ":", label="highest offset horizon")
    if summary.get("bond_band_available"):
        ax[2].plot(slips, [val(e["bond_band"]["y_m"]) for e in entries], "-", color="tab:purple", lw=1,
                   label="broken-bond band from the basement fault: highest point")
    band_breach = summary.get("bond_band_breach_slip_m")
    if band_breach is not None:
        ax[2].axvline(band_breach, color="tab:purple", lw=1, ls=":")
        ax[2].text(band_breach, 0.5 * (summary.get("geometry", {}).get("height_m") or 0),
                   f" bond band at top {band_breach:.0f} m", color="tab:purple", fontsize=8)
    breach = summary.get("breach_slip_m")
    for a in ax:
        if breach is not None:
            a.axvline(breach, color="r", lw=1, ls="--")
    if breach is not None:
        ax[2].text(breach, 0, f" breach {breach:.0f} m", color="r", va="bottom", fontsize=8)
    height = summary.get("geometry", {}).get("height_m")
    if height:
        ax[2].axhline(height, color="0.6", lw=0.8)
    ax[2].set_ylabel("fault-tip height (m)")
    ax[2].set_xlabel("slip (m)")
    ax[2].legend(fontsize=7)
    ax[2].grid(alpha=0.3)

    fig.suptitle(f"{m.get('scene', os.path.basename(os.path.abspath(run)))}: structural metrics")
    fig.tight_layout()
    tmp = out + f".tmp.{os.getpid()}.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)
    print(out)


if __name__ == "__main__":
    main(sys.argv)
