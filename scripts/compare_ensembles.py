#!/usr/bin/python3
"""Markdown tables comparing `stratadem ensemble` results (their ensemble.json, format stratadem-ensemble-1).

usage: scripts/compare_ensembles.py [--pair A:B ...] NAME=DIR_OR_JSON [NAME=DIR_OR_JSON ...]

The first table gives, for each ensemble, mean ± sd (95% CI of the mean) and n of the headline metrics of
docs/results.md. Each --pair A:B (names from the arguments) adds a table of the differences B − A with
Welch's 95% confidence interval (unequal variances, Welch–Satterthwaite degrees of freedom) and, when A and
B ran the same seeds, the paired interval over the seeds where both have a value (members with one seed
share their pregrowth pack, so the paired interval is the sharper test of what B changes); each says
whether it excludes 0. The rows are named by their keys, with units and descriptions from the files'
"definitions" (a key that a file does not define is an error, but for the interface-slip and cover-fault rows, which
come from the members' interface_slip.json and cover_faults.json, and the growth fanning, angles and onlap, newer than some kept files: they are shown where
every file defines them). Only the Python standard
library is used.
"""
import json
import math
import os
import sys

# the rows: (where, key, slip in m or None for the summary metrics); units and descriptions from the files
ROWS = [
    ("summary", "breach_slip_m", None),
    ("summary", "breached", None),
    ("at_slip", "max_limb_dip_p95_deg", 250),
    ("at_slip", "max_limb_dip_p95_deg", 750),
    ("at_slip", "max_tanh_width_m", 250),
    ("at_slip", "widening_fit_slope", 250),
    ("at_slip", "widening_fit_slope", 750),
    ("summary", "max_syncline_width_after_breach_m", None),
    ("summary", "max_anticline_width_after_breach_m", None),
    ("at_slip", "growth1_t_min_ratio", 250),
    ("at_slip", "growth1_t_max_ratio", 750),
    ("at_slip", "growth2_t_min_ratio", 1500),
    ("at_slip", "growth2_t_max_ratio", 1500),
    ("at_slip", "top_pregrowth_hw_fault_dip_deg", 1500),
    ("at_slip", "growth1_hw_fault_dip_deg", 1500),
    ("at_slip", "growth2_hw_fault_dip_deg", 1500),
    ("summary", "growth_fanning_deg_per_km", None),  # OPTIONAL
    ("summary", "pregrowth_early_growth_angle_deg", None),  # OPTIONAL
    ("summary", "pregrowth_growth_angle_deg", None),  # OPTIONAL
    ("at_slip", "growth1_onlap_m", 250),  # OPTIONAL
    ("at_slip", "growth1_onlap_m", 750),  # OPTIONAL
    ("at_slip", "growth1_onlap_m", 1500),  # OPTIONAL
    ("at_slip", "growth2_onlap_m", 1500),  # OPTIONAL
    # from the members' interface_slip.json: only where every ensemble has them (OPTIONAL)
    ("at_slip", "interface_up_dip_slip_m", 250),
    ("at_slip", "interface_up_dip_slip_m", 750),
    ("at_slip", "interface_down_dip_slip_m", 750),
    ("at_slip", "interface_slip_zone_width_m", 250),
    ("at_slip", "interface_slip_zone_widening", 250),
    ("at_slip", "interface_slip_zone_widening", 750),
    ("at_slip", "interface_up_dip_zone_width_m", 250),
    ("at_slip", "interface_up_dip_zone_widening", 250),
    ("at_slip", "interface_up_dip_zone_widening", 750),
    ("at_slip", "interface_footwall_slide_m", 750),
    # from the members' cover_faults.json: only where every ensemble has them (OPTIONAL)
    ("at_slip", "cover_faults_synthetic_n", 250),
    ("at_slip", "cover_faults_antithetic_n", 250),
    ("at_slip", "cover_faults_synthetic_n", 750),
    ("at_slip", "cover_faults_antithetic_n", 750),
    ("at_slip", "cover_faults_reaching_top_n", 750),
    ("at_slip", "cover_fault_main_dip_deg", 250),
    ("at_slip", "cover_fault_main_dip_deg", 750),
    ("at_slip", "cover_fault_surface_dip_deg", 250),
    ("at_slip", "cover_fault_surface_dip_deg", 750),
]

# rows whose keys start so (newer than some kept ensembles) are shown only where every ensemble defines them
OPTIONAL = ("interface_", "growth_fanning", "cover_fault", "pregrowth_early_growth_angle", "pregrowth_growth_angle",
            "growth1_onlap", "growth2_onlap")


def incomplete_beta(a, b, x):
    """Regularised incomplete beta I_x(a, b) by its continued fraction (modified Lentz)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    if x > (a + 1.0) / (a + b + 2.0):
        return 1.0 - incomplete_beta(b, a, 1.0 - x)
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)) / a
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    f = d
    for m in range(1, 500):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            f *= c * d
        if abs(c * d - 1.0) < 1e-15:
            break
    return front * f


def t_quantile_975(dof):
    """The 97.5% quantile of Student's t with dof (real, > 0) degrees of freedom, by bisection."""
    def upper_tail(t):
        return 0.5 * incomplete_beta(dof / 2.0, 0.5, dof / (dof + t * t))
    lo, hi = 0.0, 1000.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if upper_tail(mid) > 0.025 else (lo, mid)
    return 0.5 * (lo + hi)


def load(spec):
    name, _, path = spec.partition("=")
    if not path:
        sys.exit(f"compare_ensembles: '{spec}': expected NAME=DIR_OR_JSON")
    if os.path.isdir(path):
        path = os.path.join(path, "ensemble.json")
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"compare_ensembles: {path}: {e}")
    if data.get("format") != "stratadem-ensemble-1":
        sys.exit(f"compare_ensembles: {path}: format '{data.get('format')}', expected 'stratadem-ensemble-1'")
    for _, key, _ in ROWS:
        if not key.startswith(OPTIONAL) and key not in data.get("definitions", {}):
            sys.exit(f"compare_ensembles: {path}: no definition of metric '{key}' (its \"definitions\" lack it)")
    return name, data


def label(definitions, key, slip):
    at = "" if slip is None else f" at {slip} m"
    return f"{key}{at} ({definitions[key]['unit']})"


def stats(data, where, key, slip):
    if where == "summary":
        return data["summary"].get(key)
    for entry in data["at_slip"]:
        if abs(entry["slip_m"] - slip) < 1e-6:
            return entry["metrics"].get(key)
    return None


def values(s):
    return [v for v in (s or {}).get("values", []) if v is not None]


def fmt(v):
    return "–" if v is None else f"{v:.3g}"


def cell(s):
    if not s or not s.get("n"):
        return "–"
    ci = s.get("ci95") or [None, None]
    sd = fmt(s["sd"]) if s.get("sd") is not None else "–"
    return f"{fmt(s['mean'])} ± {sd} ({fmt(ci[0])}–{fmt(ci[1])}), n {s['n']}"


def mean_and_var_of_mean(xs):
    """Sample mean and the variance of the mean (sample variance / n) of at least 2 values."""
    m = sum(xs) / len(xs)
    return m, sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs)


def welch(a, b):
    """Mean difference b - a and its 95% Welch interval, or None when either side has fewer than 2 values."""
    if len(a) < 2 or len(b) < 2:
        return None
    (ma, va), (mb, vb) = mean_and_var_of_mean(a), mean_and_var_of_mean(b)
    if va + vb == 0.0:
        return mb - ma, mb - ma, mb - ma
    dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    half = t_quantile_975(dof) * math.sqrt(va + vb)
    return mb - ma, mb - ma - half, mb - ma + half


def paired(a, b):
    """Mean of the per-seed differences b - a and its 95% interval (Student t, n - 1), or None (< 2 pairs)."""
    d = [y - x for x, y in zip(a, b) if x is not None and y is not None]
    if len(d) < 2:
        return None
    m, v = mean_and_var_of_mean(d)
    half = t_quantile_975(len(d) - 1) * math.sqrt(v)
    return m, m - half, m + half, len(d)


def interval(d):
    if d is None:
        return "–", "–"
    return f"{fmt(d[0])} ({fmt(d[1])}–{fmt(d[2])})", "yes" if d[1] > 0 or d[2] < 0 else "no"


def main(argv):
    pairs, specs = [], []
    it = iter(argv)
    for arg in it:
        if arg == "--pair":
            pairs.append(next(it, ""))
        else:
            specs.append(arg)
    if not specs:
        sys.exit(__doc__)
    ensembles = dict(load(s) for s in specs)
    names = list(ensembles)
    definitions = ensembles[names[0]]["definitions"]
    rows = [r for r in ROWS if all(r[1] in e["definitions"] for e in ensembles.values())]
    print("| metric | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for where, key, slip in rows:
        print(f"| {label(definitions, key, slip)} | " +
              " | ".join(cell(stats(ensembles[n], where, key, slip)) for n in names) + " |")
    print()
    for key in dict.fromkeys(key for _, key, _ in rows):
        print(f"* `{key}` ({definitions[key]['unit']}): {definitions[key]['description']}")
    for pair in pairs:
        a, _, b = pair.partition(":")
        if a not in ensembles or b not in ensembles:
            sys.exit(f"compare_ensembles: --pair '{pair}': expected A:B with A and B among {names}")
        ea, eb = ensembles[a], ensembles[b]
        same_seeds = (ea.get("first_seed"), ea.get("seeds")) == (eb.get("first_seed"), eb.get("seeds"))
        print(f"\nDifference {b} − {a}: mean and 95% CI, Welch" + (" and paired by seed" if same_seeds else "") + "\n")
        print("| metric | Welch: difference (95% CI) | excludes 0 |" + (" paired: difference (95% CI), pairs | excludes 0 |" if same_seeds else ""))
        print("|---|---|---|" + ("---|---|" if same_seeds else ""))
        for where, key, slip in rows:
            sa, sb = stats(ea, where, key, slip), stats(eb, where, key, slip)
            text, excl = interval(welch(values(sa), values(sb)))
            line = f"| {label(definitions, key, slip)} | {text} | {excl} |"
            if same_seeds:
                p = paired((sa or {}).get("values", []), (sb or {}).get("values", []))
                ptext, pexcl = interval(p)
                line += f" {ptext}{', ' + str(p[3]) if p else ''} | {pexcl} |"
            print(line)

if __name__ == "__main__":
    main(sys.argv[1:])
