"""The Python reader (scripts/python/stratadem) against a real run of the stratadem binary: a short coarse
fault-fold run (a few seconds), then every reader, the units attributes and the example script."""

import os
import subprocess
import sys

import numpy as np
import pytest

SOURCE = os.environ.get("STRATADEM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("STRATADEM_BINARY", "")
sys.path.insert(0, os.path.join(SOURCE, "scripts", "python"))

import stratadem  # noqa: E402

# as tests/robustness/test_restart_kill.cpp: 1500 x 800 m, coarse, 30 m of slip, growth every 5 m
OVERRIDES = ["fault_fold.resolution=coarse", "fault_fold.width=1500", "fault_fold.height=800",
             "fault_fold.settle_time=10", "fault_fold.slip=30", "fault_fold.tip_x=750",
             "fault_fold.frame_every=4", "fault_fold.snapshot_every=10", "fault_fold.growth_interval=5",
             "fault_fold.sea_level_offset=60", "output.thermo_every=200"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    if not os.path.exists(BINARY):
        pytest.skip("STRATADEM_BINARY is not set to the stratadem program (ctest sets it)")
    out = str(tmp_path_factory.mktemp("pkg") / "run")
    args = [BINARY, "run", os.path.join(SOURCE, "experiments/fault_fold/flexural_slip_weak_growth.toml")]
    for o in OVERRIDES:
        args += ["--set", o]
    subprocess.run(args + ["--out", out, "--quiet"], check=True)
    return out


def test_load_run_reads_the_whole_directory(run_dir):
    run = stratadem.load_run(run_dir)
    assert run.finished
    assert "[fault_fold]" in run.config
    assert len(run.snapshots) == 4  # pregrowth, 10, 20, 30 m
    assert [round(s.slip) for s in run.snapshots] == [0, 10, 20, 30]
    assert len(run.frame_files) == 7  # every 4 m
    assert run.metrics is None  # `stratadem analyse` has not run


def test_a_snapshot_has_every_array_consistent(run_dir):
    snap = stratadem.load_run(run_dir).snapshots[-1]
    n = len(snap.ids)
    assert n > 100
    assert snap.positions.shape == (n, 2) and snap.velocities.shape == (n, 2)
    for a in (snap.radii, snap.layers, snap.packages, snap.materials, snap.bodies):
        assert a.shape == (n,)
    assert len(np.unique(snap.ids)) == n
    assert snap.radii.min() > 0
    assert set(np.unique(snap.packages)) <= {0, 1, 2}
    assert (snap.bodies >= 0).any() and snap.free.any()  # basement and cover
    assert snap.materials.max() < len(snap.material_names)
    assert snap.bonds.shape[1] == 2 and snap.broken.shape == (len(snap.bonds),)
    rows = snap.index_of_ids(snap.bonds[:, 0])
    assert np.array_equal(snap.ids[rows], snap.bonds[:, 0])
    assert np.isfinite(snap.sea_level) and snap.sea_level > snap.positions[:, 1].min()
    assert snap.provenance["format"] == "stratadem-snapshot-1"
    assert snap.provenance["scene"] == "flexural_slip_weak_growth"
    with pytest.raises(KeyError):
        snap.index_of_ids(np.array([snap.ids.max() + 1]))


def test_every_dataset_names_its_units(run_dir):
    snap = stratadem.load_run(run_dir).snapshots[-1]
    assert snap.units["particles/position"] == "m"
    assert snap.units["particles/velocity"] == "m/s"
    assert snap.units["particles/radius"] == "m"
    assert all(u != "" for u in snap.units.values()), snap.units
    import h5py

    names = []
    with h5py.File(snap.path, "r") as f:
        f.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset) else None)
        missing = [n for n in names if "units" not in f[n].attrs]
    assert names and not missing, missing


def test_frames_are_light_and_in_slip_order(run_dir):
    frames = stratadem.load_frames(run_dir)
    assert len(frames) == 7
    slips = [f.slip for f in frames]
    assert slips == sorted(slips) and slips[0] > 3
    assert all(not f.velocities.any() for f in frames)  # light frames carry no velocities
    assert all(len(f.bonds) > 0 for f in frames)


def test_thermo_columns_and_metrics_after_analyse(run_dir):
    t = stratadem.thermo(run_dir)
    for key in ("step", "time_s", "slip_m", "stage", "elements", "bonds_broken", "kinetic_J", "max_speed_m_s", "dt_s"):
        assert key in t, key
    assert len(t["step"]) > 5
    assert np.all(np.diff(t["step"]) > 0)
    assert set(t["stage"]) <= {"settle", "fault", "settle-growth"}
    assert t["slip_m"][-1] > 20
    subprocess.run([BINARY, "analyse", run_dir], check=True, stdout=subprocess.DEVNULL)
    m = stratadem.metrics(run_dir)
    assert isinstance(m, dict) and m


def test_not_a_snapshot_is_refused_with_its_name(run_dir):
    with pytest.raises(OSError):
        stratadem.load_snapshot(os.path.join(run_dir, "thermo.csv"))
    with pytest.raises(FileNotFoundError):
        stratadem.load_run(os.path.join(run_dir, "absent"))


def test_the_example_plots_the_horizons(run_dir, tmp_path):
    out = str(tmp_path / "horizons.png")
    script = os.path.join(SOURCE, "scripts/python/examples/plot_horizon.py")
    subprocess.run([sys.executable, script, run_dir, "--out", out], check=True, stdout=subprocess.DEVNULL)
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
