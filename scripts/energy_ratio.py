#!/usr/bin/python3
"""Kinetic-to-elastic energy ratio during the loading of fault-fold runs, from their thermo.csv.

For each run directory (or thermo.csv) given: the rows of the fault stage (stage == "fault") past the first
--from-slip metres of slip (default 20 m: the start-up transient), and over them the median, 95th percentile
and maximum of `kinetic_to_elastic` (kinetic energy / elastic energy of contacts and bonds, both J per metre).
A small ratio says the loading is quasi-static (docs/error-vs-time.md, "Kinetic to elastic energy").

usage: scripts/energy_ratio.py RUN_DIR_OR_THERMO_CSV ... [--from-slip M]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "python"))
import stratadem  # noqa: E402  (scripts/python: the run readers)


def thermo_path(path):
    return os.path.join(path, "thermo.csv") if os.path.isdir(path) else path


def loading_ratios(path, from_slip_m):
    """The kinetic_to_elastic values of the fault-stage rows with slip_m >= from_slip_m."""
    t = stratadem.thermo_file(path)
    missing = {"stage", "slip_m", "kinetic_to_elastic"} - set(t)
    if missing:
        raise ValueError(f"{path}: no column {', '.join(sorted(missing))} (a stratadem thermo.csv was expected)")
    return t["kinetic_to_elastic"][(t["stage"] == "fault") & (t["slip_m"] >= from_slip_m)].tolist()


def summary(values):
    v = np.asarray(values, dtype=float)
    return {"rows": v.size, "median": float(np.median(v)), "p95": float(np.percentile(v, 95)), "max": float(v.max())}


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
