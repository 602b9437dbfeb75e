"""Read stratadem run directories with numpy and h5py (Debian's python3-numpy, python3-h5py).

    import sys; sys.path.insert(0, "scripts/python")
    import stratadem
    run = stratadem.load_run("runs/flexural_slip_weak_growth-seed1")
    snap = run.snapshots[-1]            # the last snapshot, a stratadem.Snapshot
    snap.positions[snap.layers == 10]   # (n, 2) array of x, y in m
    stratadem.thermo(run.path)["kinetic_J"]

Every array is a numpy array in SI units (the files' own "units" attributes; docs/output-format.md).
"""

from .reader import Run, Snapshot, load_frames, load_run, load_snapshot, metrics, thermo, thermo_file

__all__ = ["Run", "Snapshot", "load_run", "load_snapshot", "load_frames", "thermo", "thermo_file", "metrics"]
