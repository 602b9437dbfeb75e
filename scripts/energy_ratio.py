#!/usr/bin/python3
"""Kinetic-to-elastic energy ratio during the loading of fault-fold runs, from their thermo.csv.

For each run directory (or thermo.csv) given: the rows of the fault stage (stage == "fault") past the first
--from-slip metres of slip (default 20 m: the start-up transient), and over them the median, 95th percentile
and maximum of `kinetic_to_elastic` (kinetic energy / elastic energy of contacts and bonds, both J per metre).
A small ratio says the loading is quasi-static (docs/error-vs-time.md, "Kinetic to elastic energy").

usage: scripts/energy_ratio.py RUN_DIR_OR_THERMO_CSV ... [--from-slip M]
"""
import argparse
import csv
import os
import sys


def thermo_path(path):
    return os.path.join(path, "thermo.csv") if os.path.isdir(path) else path


def loading_ratios(path, from_slip_m):
    """The kinetic_to_elastic values of the fault-stage rows with slip_m >= from_slip_m."""
    with open(path, newline="") as f:
        rows = csv.DictReader(f)
        missing = {"stage", "slip_m", "kinetic_to_elastic"} - set(rows.fieldnames or [])
        if missing:
            raise ValueError(f"{path}: no column {', '.join(sorted(missing))} (a stratadem thermo.csv was expected)")
        return [float(r["kinetic_to_elastic"]) for r in rows
                if r["stage"] == "fault" and float(r["slip_m"]) >= from_slip_m]


def quantile(sorted_values, q):
    """Linear interpolation between order statistics (numpy's default)."""
    pos = q * (len(sorted_values) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (pos - lo) * (sorted_values[hi] - sorted_values[lo])


def summary(values):
    v = sorted(values)
    return {"rows": len(v), "median": quantile(v, 0.5), "p95": quantile(v, 0.95), "max": v[-1]}


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", help="run directories or thermo.csv files")
    p.add_argument("--from-slip", type=float, default=20.0, help="leave out the first M m of slip (default 20)")
    a = p.parse_args(argv)
    print("| run | fault rows | median | 95th percentile | max |")
    print("|---|---:|---:|---:|---:|")
    for run in a.runs:
        path = thermo_path(run)
        if not os.path.isfile(path):
            sys.exit(f"energy_ratio: {path}: no such file (a run directory with thermo.csv was expected)")
        try:
            values = loading_ratios(path, a.from_slip)
        except ValueError as e:
            sys.exit(f"energy_ratio: {e}")
        if not values:
            sys.exit(f"energy_ratio: {path}: no fault-stage row past {a.from_slip:g} m of slip")
        s = summary(values)
        print(f"| {run} | {s['rows']} | {s['median']:.4f} | {s['p95']:.4f} | {s['max']:.4f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
