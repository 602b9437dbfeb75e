"""The readers behind the stratadem package: snapshots and light frames (HDF5), thermo.csv, metrics.json."""

import csv
import glob
import json
import lzma
import os
from dataclasses import dataclass, field

import h5py
import numpy as np

SNAPSHOT_FORMAT = "stratadem-snapshot-1"


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


@dataclass
class Snapshot:
    """One snapshot or light frame. Per particle (n rows): ids, positions and velocities ((n, 2), m and
    m/s; a light frame's velocities are zero), radii (m), layers, packages (0 pregrowth, 1 early, 2 late
    growth), materials (index into material_names) and bodies (-1 free, else the kinematic body: the
    basement). Per bond (m rows): bonds ((m, 2) particle ids) and broken (bool)."""

    path: str
    step: int
    time: float  # s of model time
    slip: float  # m (0 without a fault)
    label: str
    sea_level: float  # m (nan: none, or written before the attribute existed)
    ids: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    radii: np.ndarray
    layers: np.ndarray
    packages: np.ndarray
    materials: np.ndarray
    bodies: np.ndarray
    bonds: np.ndarray
    broken: np.ndarray
    material_names: list
    provenance: dict = field(repr=False)
    units: dict = field(repr=False)  # dataset path -> its "units" attribute ("" where a file has none)

    @property
    def free(self):
        """A mask of the free (not kinematic) particles."""
        return self.bodies < 0

    def index_of_ids(self, ids):
        """Rows of these particle ids (e.g. the bonds' ends: snap.index_of_ids(snap.bonds[:, 0]))."""
        order = np.argsort(self.ids)
        at = np.searchsorted(self.ids, ids, sorter=order)
        rows = order[np.clip(at, 0, len(order) - 1)]
        if len(rows) and not np.array_equal(self.ids[rows], np.asarray(ids)):
            raise KeyError(f"{self.path}: some ids are not particles of this snapshot")
        return rows


def load_snapshot(path):
    """A snapshot or light frame file (snapshots/snap_NNNN.h5, frames/frame_NNNN.h5) as a Snapshot."""
    with h5py.File(path, "r") as f:
        fmt = _text(f.attrs.get("format", ""))
        if fmt != SNAPSHOT_FORMAT:
            raise ValueError(f"{path}: not a stratadem snapshot (format '{fmt}', expected '{SNAPSHOT_FORMAT}')")
        units = {}

        def read(name):
            d = f[name]
            units[name] = _text(d.attrs.get("units", ""))
            return d[()]

        p = "particles/"
        attrs = {k: (_text(v) if isinstance(v, (bytes, str)) else v) for k, v in f.attrs.items()}
        snap = Snapshot(
            path=path,
            step=int(attrs["step"]),
            time=float(attrs["time"]),
            slip=float(attrs["slip"]),
            label=attrs["label"],
            sea_level=float(attrs.get("sea_level", np.nan)),
            ids=read(p + "id"),
            positions=read(p + "position")[:, :2],
            velocities=read(p + "velocity")[:, :2],
            radii=read(p + "radius"),
            layers=read(p + "layer"),
            packages=read(p + "package"),
            materials=read(p + "material"),
            bodies=read(p + "body"),
            bonds=np.stack([read("bonds/a"), read("bonds/b")], axis=1),
            broken=read("bonds/broken").astype(bool),
            material_names=[_text(n) for n in read("materials/names")],
            provenance={k: attrs[k] for k in attrs if k not in ("step", "time", "slip", "label", "sea_level")},
            units=units,
        )
    return snap


def _numbered(run_dir, folder, stem):
    return sorted(glob.glob(os.path.join(run_dir, folder, stem + "_*.h5")))


def load_frames(run_dir):
    """Every light frame of a fault-fold run (frames/frame_NNNN.h5, every fault_fold.frame_every of slip), in order."""
    return [load_snapshot(p) for p in _numbered(run_dir, "frames", "frame")]


def thermo(run_dir):
    """thermo.csv as a dict of numpy arrays, one per column (float; 'stage' as strings; 'step' as int).
    Columns and units: docs/output-format.md."""
    return thermo_file(os.path.join(run_dir, "thermo.csv"))


def thermo_file(path):
    """A thermo.csv given by its own path, read as thermo() reads a run's."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    out = {}
    for key in rows[0]:
        values = [r[key] for r in rows]
        if key == "stage":
            out[key] = np.array(values)
        elif key == "step":
            out[key] = np.array(values, dtype=np.int64)
        else:
            out[key] = np.array(values, dtype=float)
    return out


def metrics(run_dir):
    """metrics.json (written by `stratadem analyse RUN_DIR`; metrics.json.xz is read too) as a dict; None if absent."""
    for name, opener in (("metrics.json", open), ("metrics.json.xz", lzma.open)):
        path = os.path.join(run_dir, name)
        if os.path.exists(path):
            with opener(path, "rt") as f:
                return json.load(f)
    return None


@dataclass
class Run:
    """A run directory: its resolved configuration (text), snapshots (loaded), light frame files (paths; load
    them with load_frames or load_snapshot), thermo (dict or None), metrics (dict or None) and log (text)."""

    path: str
    config: str
    snapshots: list
    frame_files: list
    thermo: dict
    metrics: dict
    log: str = field(repr=False)

    @property
    def finished(self):
        """Whether the run ended ("done: ..." is the log's last line)."""
        lines = [l for l in self.log.splitlines() if l.strip()]
        return bool(lines) and lines[-1].startswith("done:")


def load_run(run_dir):
    """A run directory written by `stratadem run`."""
    if not os.path.isdir(run_dir):
        raise FileNotFoundError(f"{run_dir}: not a run directory")

    def read_text(name):
        path = os.path.join(run_dir, name)
        return open(path).read() if os.path.exists(path) else ""

    has_thermo = os.path.exists(os.path.join(run_dir, "thermo.csv"))
    return Run(
        path=run_dir,
        config=read_text("config.resolved.toml"),
        snapshots=[load_snapshot(p) for p in _numbered(run_dir, "snapshots", "snap")],
        frame_files=_numbered(run_dir, "frames", "frame"),
        thermo=thermo(run_dir) if has_thermo else None,
        metrics=metrics(run_dir),
        log=read_text("log.txt"),
    )
