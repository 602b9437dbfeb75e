#!/usr/bin/python3
"""Checks scripts/trishear_zone.py on synthetic runs: a trishear zone equal to the DEM's monocline zone gives an
overlap of 1 and a width ratio of 1, a disjoint one 0, and a horizon below the final tip is not counted; the
same against the interface-slip zones of interface_slip.json, at the snapshot nearest the fit's slip."""
import importlib.util
import json
import os
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "trishear_zone.py")
spec = importlib.util.spec_from_file_location("trishear_zone", SCRIPT)
tz = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tz)


def run_dir(zones, tip_z=100.0):
    """A run whose entry at 250 m has one pregrowth horizon per (z_ref, [x0, x1]) of `zones`; the trishear zone
    widens upward from (3000, tip_z): its edges reach x = 3000 -/+ (z - tip_z) / 2."""
    d = tempfile.mkdtemp()
    horizons = [{"package": 0, "z_ref_m": z, "zone_m": zone} for z, zone in zones]
    horizons.append({"package": 1, "z_ref_m": 900.0, "zone_m": [0.0, 1.0]})  # growth: never counted
    with open(os.path.join(d, "metrics.json"), "w") as f:
        json.dump({"entries": [{"slip_m": 250.0, "horizons": horizons}]}, f)
    top = 2100.0
    fit = {"target_slip_m": 250.0, "slip_m": 250.0, "best": {"final_tip_y_m": tip_z},
           "zone_edges": [[[3000.0, tip_z], [3000.0 + (top - tip_z) / 2, top]],
                          [[3000.0, tip_z], [3000.0 - (top - tip_z) / 2, top]]]}
    with open(os.path.join(d, "trishear.json"), "w") as f:
        json.dump({"fits": [fit]}, f)
    # the same zones as interface-slip zones at 250 m; the snapshot at 500 m has none and is not the nearest
    interfaces = [{"z_ref_m": z, "zone": {"x0_m": zone[0], "x1_m": zone[1]}, "up_dip_zone": None} for z, zone in zones]
    interfaces.append({"z_ref_m": 1500.0, "zone": None})  # no zone: never counted
    with open(os.path.join(d, "interface_slip.json"), "w") as f:
        json.dump({"snapshots": [{"slip_m": 250.0, "interfaces": interfaces},
                                 {"slip_m": 500.0, "interfaces": [{"z_ref_m": 1100.0, "zone": {"x0_m": 0.0, "x1_m": 1.0}}]}]}, f)
    return d


class TrishearZone(unittest.TestCase):
    def test_the_same_zone_overlaps_fully(self):
        rows = tz.rows_of(run_dir([(1100.0, [2500.0, 3500.0])]), tz.monocline_zones)  # trishear at 1100 m: 2500 ... 3500
        (overlap, ratio), = rows[250]
        self.assertAlmostEqual(overlap, 1.0)
        self.assertAlmostEqual(ratio, 1.0)

    def test_a_disjoint_zone_does_not_overlap_and_half_a_zone_gives_half(self):
        rows = tz.rows_of(run_dir([(1100.0, [4000.0, 4500.0]), (1100.0, [2500.0, 3000.0])]), tz.monocline_zones)
        self.assertAlmostEqual(rows[250][0][0], 0.0)
        self.assertAlmostEqual(rows[250][1][0], 0.5)
        self.assertAlmostEqual(rows[250][1][1], 2.0)

    def test_a_horizon_below_the_final_tip_is_not_counted(self):
        rows = tz.rows_of(run_dir([(50.0, [2900.0, 3100.0]), (600.0, [2750.0, 3250.0])]), tz.monocline_zones)
        self.assertEqual(len(rows[250]), 1)
        self.assertAlmostEqual(rows[250][0][0], 1.0)

    def test_interface_slip_zones_are_read_from_the_nearest_snapshot(self):
        run = run_dir([(1100.0, [2500.0, 3000.0]), (50.0, [2900.0, 3100.0])])
        rows = tz.rows_of(run, tz.AGAINST["slip"][0])
        self.assertEqual(len(rows[250]), 1)
        self.assertAlmostEqual(rows[250][0][0], 0.5)
        self.assertAlmostEqual(rows[250][0][1], 2.0)
        self.assertEqual(tz.rows_of(run, tz.AGAINST["up-dip"][0]), {})  # no interface has an up-dip zone


if __name__ == "__main__":
    unittest.main()
