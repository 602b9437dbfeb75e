"""Opened with ParaView's own Python (pvbatch): snapshots.xdmf and frames.xdmf of a run directory show every
time step, every particle and bond, and every per-particle array, as the HDF5 files hold them.
Usage: pvbatch check_xdmf.py RUN_DIR"""

import glob
import os
import sys

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview.simple import Xdmf3ReaderS
from vtk.util.numpy_support import vtk_to_numpy

run_dir = sys.argv[1]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def blocks(data):
    """The leaf datasets of a time step, by what they hold (the reader keeps no grid names): {"particles":
    the one with point arrays, "bonds": the one with the cell array "broken"}; an unknown leaf as "other"."""
    out = {}
    if not hasattr(data, "NewIterator"):  # one grid, not a collection of particles and bonds
        check(False, f"one {data.GetClassName()}, not the particles and the bonds")
        return {"particles": data}
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        leaf = it.GetCurrentDataObject()
        if leaf.GetPointData().GetNumberOfArrays():
            kind = "particles"
        elif leaf.GetCellData().GetArray("broken") is not None:
            kind = "bonds"
        else:
            kind = "other"
        check(kind not in out, f"two leaves of kind {kind}")
        out[kind] = leaf
        it.GoToNextItem()
    return out


def arrays(fielddata):
    return {fielddata.GetArrayName(i) for i in range(fielddata.GetNumberOfArrays())}


for xdmf, pattern in (("snapshots.xdmf", "snapshots/snap_*.h5"), ("frames.xdmf", "frames/frame_*.h5")):
    files = sorted(glob.glob(os.path.join(run_dir, pattern)))
    check(len(files) > 1, f"{pattern}: fewer than two files")
    reader = Xdmf3ReaderS(FileName=[os.path.join(run_dir, xdmf)])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    check(len(times) == len(files), f"{xdmf}: {len(times)} time steps for {len(files)} files")
    for t, path in zip(times, files):
        with h5py.File(path, "r") as h:
            slip = float(h.attrs["slip"])
            ids = h["particles/id"][()]
            broken = h["bonds/broken"][()]
            per_particle = {k for k in h["particles"] if k not in ("position", "vertex")}
            positions = h["particles/position"][()]
        where = f"{xdmf} at {t} ({os.path.basename(path)})"
        check(abs(t - slip) < 1e-9 * max(1.0, abs(slip)), f"{where}: time {t} is not the slip {slip} m")
        reader.UpdatePipeline(t)
        grids = blocks(sm.Fetch(reader))
        check(set(grids) == {"particles", "bonds"}, f"{where}: grids {sorted(grids)}")
        p, b = grids.get("particles"), grids.get("bonds")
        if p is None or b is None:
            continue
        check(p.GetNumberOfPoints() == len(ids), f"{where}: {p.GetNumberOfPoints()} points for {len(ids)} particles")
        check(p.GetNumberOfCells() == len(ids), f"{where}: {p.GetNumberOfCells()} vertex cells")
        check(arrays(p.GetPointData()) == per_particle, f"{where}: point arrays {sorted(arrays(p.GetPointData()))}")
        check({"slip", "time"} <= arrays(p.GetFieldData()), f"{where}: field arrays {sorted(arrays(p.GetFieldData()))}")
        check(np.array_equal(vtk_to_numpy(p.GetPointData().GetArray("id")), ids), f"{where}: ids differ")
        check(np.allclose(vtk_to_numpy(p.GetPoints().GetData()), positions, rtol=0, atol=0), f"{where}: positions differ")
        check(b.GetNumberOfCells() == len(broken), f"{where}: {b.GetNumberOfCells()} bond cells for {len(broken)} bonds")
        check(np.array_equal(vtk_to_numpy(b.GetCellData().GetArray("broken")), broken), f"{where}: broken flags differ")
        if b.GetNumberOfCells():
            check(b.GetCell(0).GetNumberOfPoints() == 2, f"{where}: a bond cell without two nodes")
    print(f"{xdmf}: {len(times)} time steps checked")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("ParaView shows both XDMF files completely")
