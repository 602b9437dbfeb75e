#!/usr/bin/python3
"""Figures of a `stratadem lab` directory (like Fig. 1e of Hardy 2019).

usage: MPLBACKEND=Agg scripts/plot_lab.py LAB_DIR/results.json [OUT.png]

ucs / biaxial: axial stress against axial strain for every test (curves/*.csv), the broken-bond
fraction beneath; biaxial adds the peak stresses against the confining stress with the Mohr-Coulomb
fit. repose: the pile's surface and the fitted slope. calibrate: the worst relative error of each
evaluation. Default output: figures/lab_<test>.png next to results.json.
"""
import csv
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402


def val(x):
    """A JSON number (null: not defined, e.g. the sd of one value) as float."""
    return float("nan") if x is None else float(x)


def read_curve(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return ([float(r["axial_strain"]) * 100 for r in rows], [float(r["sigma1_Pa"]) * 1e-6 for r in rows],
            [float(r["broken_fraction"]) * 100 for r in rows])


def curves_panel(ax, ax_b, folder, title):
    for path in sorted(glob.glob(os.path.join(folder, "curves", "*.csv"))):
        eps, sig, broken = read_curve(path)
        label = os.path.basename(path)[:-4].replace("_", " ")
        line, = ax.plot(eps, sig, lw=1.2, label=label)
        ax_b.plot(eps, broken, lw=1.0, color=line.get_color())
    ax.set_ylabel("axial stress $\\sigma_1$ (MPa)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    ax_b.set_xlabel("axial strain (%)")
    ax_b.set_ylabel("broken bonds (%)")
    ax_b.grid(alpha=0.3)


def main():
    src = sys.argv[1]
    folder = os.path.dirname(os.path.abspath(src))
    with open(src) as f:
        res = json.load(f)
    test = res["test"]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(folder, "figures", "lab_%s.png" % test)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    mat = res.get("material", {}).get("name", "")
    head = "%s, material '%s', %s resolution" % (res.get("scene", ""), mat, res.get("resolution", ""))
    if test in ("ucs", "biaxial"):
        ncol = 2 if test == "biaxial" else 1
        fig = plt.figure(figsize=(6.5 * ncol, 6.5))
        ax = fig.add_subplot(2, ncol, 1)
        ax_b = fig.add_subplot(2, ncol, ncol + 1, sharex=ax)
        if test == "ucs":
            e, u = res["young_modulus_Pa"], res["ucs_Pa"]
            title = "UCS %.2f ± %.2f MPa, E %.3f ± %.3f GPa (n = %d)" % (
                val(u["mean"]) * 1e-6, val(u["sd"]) * 1e-6, val(e["mean"]) * 1e-9, val(e["sd"]) * 1e-9, u["n"])
        else:
            p, c = res["friction_angle_deg"], res["cohesion_Pa"]
            title = "phi %.1f ± %.1f deg, c %.2f ± %.2f MPa (n = %d)" % (
                val(p["mean"]), val(p["sd"]), val(c["mean"]) * 1e-6, val(c["sd"]) * 1e-6, p["n"])
        curves_panel(ax, ax_b, folder, title)
        if test == "biaxial":
            mc = fig.add_subplot(1, 2, 2)
            for s in res["series"]:
                s3 = [t["confining_Pa"] * 1e-6 for t in s["tests"]]
                s1 = [t["peak_sigma1_Pa"] * 1e-6 for t in s["tests"]]
                fit = s["mohr_coulomb"]
                pts = mc.plot(s3, s1, "o", label="seed %d: phi %.1f, c %.2f MPa, R² %.3f" % (
                    s["seed"], fit["friction_angle_deg"], fit["cohesion_Pa"] * 1e-6, fit["r2"]))
                xs = [0, max(s3)]
                mc.plot(xs, [fit["intercept_ucs_Pa"] * 1e-6 + fit["slope_q"] * x for x in xs], "-",
                        color=pts[0].get_color(), lw=0.8)
            mc.set_xlabel("confining stress $\\sigma_3$ (MPa)")
            mc.set_ylabel("peak $\\sigma_1$ (MPa)")
            mc.set_title("Mohr-Coulomb fit: $\\sigma_1$ = UCS + q $\\sigma_3$")
            mc.grid(alpha=0.3)
            mc.legend(fontsize=7)
        fig.suptitle(head, fontsize=10)
    elif test == "repose":
        fig, ax = plt.subplots(figsize=(9, 4))
        ax.plot(res["surface_x_m"], res["surface_y_m"], ".-", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlabel("distance from the wall (m)")
        ax.set_ylabel("surface height (m)")
        ax.set_title("%s: angle of repose %.1f deg (R² %.3f, %s)" % (
            head, res["angle_of_repose_deg"], res["fit_r2"], "at rest" if res["at_rest"] else "NOT at rest"),
            fontsize=9)
        ax.grid(alpha=0.3)
    else:
        fig, ax = plt.subplots(figsize=(7, 4))
        worst = [100 * h["worst_relative_error"] for h in res["history"]]
        ax.semilogy(range(1, len(worst) + 1), worst, "o-")
        ax.axhline(100 * res["tolerance"], color="k", ls="--", lw=0.8, label="tolerance")
        ax.set_xlabel("evaluation")
        ax.set_ylabel("worst relative error (%)")
        targets = ", ".join("%s=%g" % kv for kv in res["targets"].items())
        ax.set_title("calibration of '%s' (%s resolution) to %s" % (mat, res["resolution"], targets), fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
