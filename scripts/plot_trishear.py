#!/usr/bin/python3
"""Figures of a trishear fit to a run's pregrowth horizons (written by `stratadem trishear RUN_DIR`).

usage: scripts/plot_trishear.py TRISHEAR_JSON OUT_DIR

For every fit in TRISHEAR_JSON (docs/trishear.md) writes OUT_DIR/trishear_NNNN.png (NNNN: the slip in m),
two panels in the canonical frame of metrics.json (hanging wall on the right):
  - top, the deformed section: the DEM horizons (the top of each pregrowth layer, in the colours of the
    snapshot figures: two layers yellow, two red, ...), the best-fit trishear model of each horizon (black
    dashed: the horizon's restored line carried forward), the trishear zone at the end (its two edges from
    the final tip, grey) and the fault from the initial to the final tip (black);
  - bottom, the restoration: each DEM horizon restored by the best fit (dots) and its straight line.
Prints each file written.
"""
import json
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PREGROWTH = ("#f2d16b", "#c8553d")  # core/render/render.cpp: layers 0, 1 the first colour, 2, 3 the second, ...


def fail(msg):
    print(f"plot_trishear.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def colour(layer):
    return PREGROWTH[(layer % 4) // 2]


def plot_fit(fit, out_png):
    best = fit["best"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(11, 9.5))
    zs = [z for h in fit["horizons"] for key in ("dem", "restored") for _, z in h[key]]
    xs = [x for h in fit["horizons"] for x, _ in h["dem"]]
    for h in fit["horizons"]:
        dem = np.asarray(h["dem"])
        model = np.asarray(h["modelled"])
        rest = np.asarray(h["restored"])
        c = colour(h["layer"])
        top.plot(dem[:, 0], dem[:, 1], "-", color=c, lw=1.6)
        top.plot(model[:, 0], model[:, 1], "--", color="k", lw=0.6)
        bottom.plot(rest[:, 0], rest[:, 1], ".", color=c, ms=2)
        a = np.polyfit(rest[:, 0], rest[:, 1], 1)
        bottom.plot(rest[:, 0], np.polyval(a, rest[:, 0]), "-", color="k", lw=0.5)
    for edge in fit["zone_edges"]:
        e = np.asarray(edge)
        top.plot(e[:, 0], e[:, 1], "-", color="0.45", lw=1.2)
    top.plot([best["tip_x_m"], best["final_tip_x_m"]], [best["tip_y_m"], best["final_tip_y_m"]], "-", color="k", lw=1.5)
    top.plot([best["final_tip_x_m"]], [best["final_tip_y_m"]], "o", color="k", ms=4)
    sp = fit["spread"]
    top.set_title(
        "slip %.0f m: DEM horizons (colour), best-fit trishear (dashed), zone edges (grey), fault tip path (black)\n"
        "P/S %.2f [%.2f-%.2f], apical angle %.1f deg [%.1f-%.1f], dip %.1f deg, trishear slip %.0f m, RMS misfit %.2f m"
        % (fit["slip_m"], best["ps"], sp["ps"][0], sp["ps"][1], best["apical_deg"], sp["apical_deg"][0],
           sp["apical_deg"][1], best["dip_deg"], best["slip_m"], fit["misfit_m"]), fontsize=9)
    bottom.set_title("DEM horizons restored by the best fit (dots) and their straight lines", fontsize=9)
    for ax in (top, bottom):
        ax.set_ylabel("height above the basement top (m)")
        ax.set_xlim(min(xs) - 50, max(xs) + 50)
        ax.set_ylim(min(min(zs), 0) - 300, max(zs) + 150)
        ax.set_aspect("equal", adjustable="box")
    bottom.set_xlabel("x (m), hanging wall on the right")
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        fail("usage: plot_trishear.py TRISHEAR_JSON OUT_DIR")
    try:
        with open(argv[1]) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{argv[1]}: {e}")
    if "fits" not in doc:
        fail(f"{argv[1]}: no 'fits' (not a trishear.json)")
    os.makedirs(argv[2], exist_ok=True)
    for fit in doc["fits"]:
        png = os.path.join(argv[2], "trishear_%04d.png" % round(fit["slip_m"]))
        plot_fit(fit, png)
        print(png)


if __name__ == "__main__":
    main(sys.argv)
