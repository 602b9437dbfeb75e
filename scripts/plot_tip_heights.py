#!/usr/bin/python3
"""Fault-tip height against slip for several runs, one colour each (docs/metrics.md, "Breaching and the fault tip").

usage: scripts/plot_tip_heights.py OUT.png NAME=METRICS_JSON [NAME=METRICS_JSON ...]

Each METRICS_JSON is a metrics.json of `stratadem analyse` (or a kept metrics.json.xz). Solid: the running
maximum of the tip height from horizon continuity (`tip_height_envelope_m`: the highest pregrowth horizon
offset with every one below it, z_ref above the basement top); dotted: the running maximum of the strain-band
tip's height (`strain_tip.y_m`, incremental strain over 50 m of slip); a cross at the breach slip on the top
pregrowth horizon's height. Prints the file written.
"""
import json
import lzma
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402


def fail(msg):
    print(f"plot_tip_heights.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        opener = lzma.open if path.endswith(".xz") else open
        with opener(path, "rt") as f:
            doc = json.load(f)
    except (OSError, ValueError, lzma.LZMAError) as err:
        fail(f"cannot read '{path}': {err}")
    if doc.get("format") != "stratadem-metrics-1":
        fail(f"'{path}' is not a metrics.json (format stratadem-metrics-1)")
    return doc


def running_max(values):
    out, best = [], float("nan")
    for v in values:
        if v is not None and (best != best or v > best):
            best = v
        out.append(best)
    return out


def main(argv):
    if len(argv) < 3 or any("=" not in a for a in argv[2:]):
        fail("usage: plot_tip_heights.py OUT.png NAME=METRICS_JSON [NAME=METRICS_JSON ...]")
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for k, arg in enumerate(argv[2:]):
        name, path = arg.split("=", 1)
        doc = load(path)
        entries = doc["entries"]
        slips = [e["slip_m"] for e in entries]
        colour = f"C{k}"
        ax.plot(slips, [e.get("tip_height_envelope_m") for e in entries], "-", color=colour, lw=2, label=name)
        strain = [(e.get("strain_tip") or {}).get("y_m") for e in entries]
        ax.plot(slips, running_max(strain), ":", color=colour, lw=1.2)
        breach = doc["summary"].get("breach_slip_m")
        if breach is not None:
            e = min(entries, key=lambda e: abs(e["slip_m"] - breach))
            top = [h for h in e["horizons"] if h.get("layer") == e.get("top_pregrowth_layer")]
            if top and top[0].get("z_ref_m") is not None:
                ax.plot([breach], [top[0]["z_ref_m"]], "x", color=colour, ms=9, mew=2)
    ax.set_xlabel("slip on the basement fault (m)")
    ax.set_ylabel("height above the basement top (m)")
    ax.set_title("fault tip: horizon continuity (solid, running max), strain band (dotted, running max); "
                 "x = breach", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = argv[1] + ".tmp.png"
    fig.savefig(tmp, dpi=150)
    os.replace(tmp, argv[1])
    print(argv[1])


if __name__ == "__main__":
    main(sys.argv)
