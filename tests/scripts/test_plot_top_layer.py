#!/usr/bin/python3
"""Checks scripts/plot_top_layer.py on a small synthetic snapshot: which discs it colours as the top
pregrowth layer (from metrics.json, else the highest pregrowth layer), growth and basement; that it writes
the figure; and its errors (missing file, bad --box, wrong number of --label) with exit status 2."""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "plot_top_layer.py")
spec = importlib.util.spec_from_file_location("plot_top_layer", SCRIPT)
ptl = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ptl)


def write_snapshot(path, slip=250.0):
    """Six discs: basement (body 0), pregrowth layers 0, 1, 2 (2 is the top), growth packages 1 and 2."""
    layer = np.array([0, 0, 1, 2, 3, 4], dtype=np.int32)
    package = np.array([0, 0, 0, 0, 1, 2], dtype=np.int32)
    body = np.array([0, -1, -1, -1, -1, -1], dtype=np.int32)
    pos = np.array([[x * 20.0, y * 20.0, 0.0] for x, y in [(0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (5, 5)]])
    with h5py.File(path, "w") as f:
        p = f.create_group("particles")
        p["position"] = pos
        p["radius"] = np.full(6, 10.0)
        p["layer"] = layer
        p["package"] = package
        p["body"] = body
        f.attrs["slip"] = slip


class PlotTopLayer(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run_dir = os.path.join(self.tmp.name, "run")
        os.makedirs(os.path.join(self.run_dir, "snapshots"))
        self.snap = os.path.join(self.run_dir, "snapshots", "snap_0001.h5")
        write_snapshot(self.snap)

    def tearDown(self):
        self.tmp.cleanup()

    def run_script(self, *args):
        return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                              env=dict(os.environ, MPLBACKEND="Agg"))

    def test_colours(self):
        c = ptl.colours(ptl.read(self.snap), top=[2])
        self.assertEqual(c[0], ptl.BASEMENT)
        self.assertEqual(list(c[1:3]), [ptl.PREGROWTH[0], ptl.PREGROWTH[1]])  # layers 0 and 1 alternate
        self.assertEqual(c[3], ptl.TOP)
        self.assertEqual(list(c[4:]), [ptl.GROWTH[0], ptl.GROWTH[1]])

    def test_top_layer_from_metrics(self):
        self.assertIsNone(ptl.top_layer_from_metrics(self.snap, 250.0))  # no metrics.json
        with open(os.path.join(self.run_dir, "metrics.json"), "w") as f:
            json.dump({"entries": [{"slip_m": 0.0, "top_pregrowth_layer": 9},
                                   {"slip_m": 250.0004, "top_pregrowth_layer": 1,
                                    "horizons": [{"layer": 0}, {"layer": 1, "merged_layers": [2]}]}]}, f)
        self.assertEqual(ptl.top_layer_from_metrics(self.snap, 250.0), [1, 2])  # with its merged sliver
        self.assertIsNone(ptl.top_layer_from_metrics(self.snap, 500.0))

    def test_broken_pregrowth_bonds(self):
        s = ptl.read(self.snap)
        self.assertEqual(len(ptl.broken_pregrowth_bonds(s)[0]), 0)  # a file without bonds
        with h5py.File(self.snap, "a") as f:
            f["particles/id"] = np.arange(10, 16)
            b = f.create_group("bonds")
            # ids 11-12 broken (pregrowth), 12-13 intact (pregrowth), 13-14 broken (to growth), 10-11 broken (basement)
            b["a"] = np.array([11, 12, 13, 10])
            b["b"] = np.array([12, 13, 14, 11])
            b["broken"] = np.array([1, 0, 1, 1], dtype=np.uint8)
        segments, total = ptl.broken_pregrowth_bonds(ptl.read(self.snap))
        self.assertEqual(total, 2)
        self.assertEqual(segments.shape, (1, 2, 2))
        self.assertEqual(segments[0].tolist(), [[20.0, 20.0], [40.0, 40.0]])
        out = os.path.join(self.tmp.name, "bonds.png")
        r = self.run_script("--broken-bonds", "--out", out, self.snap)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(out))

    def test_writes_the_figure(self):
        out = os.path.join(self.tmp.name, "fig.png")
        r = self.run_script("--box=-20,120,-20,120", "--label", "synthetic", "--out", out, self.snap, self.snap)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertFalse(os.path.exists(out + ".tmp.png"))

    def test_errors(self):
        out = os.path.join(self.tmp.name, "fig.png")
        for args, text in [((os.path.join(self.tmp.name, "absent.h5"),), "does not exist"),
                           (("--box", "5,1,0,1", self.snap), "--box '5,1,0,1'"),
                           (("--label", "a", "--label", "b", "--label", "c", self.snap, self.snap), "3 --label")]:
            r = self.run_script("--out", out, *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(text, r.stderr)
            self.assertFalse(os.path.exists(out))
        bad = os.path.join(self.tmp.name, "bad.h5")
        with h5py.File(bad, "w") as f:
            f["x"] = [1]
        r = self.run_script("--out", out, bad)
        self.assertEqual(r.returncode, 2)
        self.assertIn("is not a stratadem snapshot", r.stderr)


if __name__ == "__main__":
    unittest.main()
