#!/usr/bin/python3
"""Checks scripts/energy_ratio.py: which thermo rows it takes (fault stage, past the start-up slip), its
quantiles against hand values, and its errors on a file that is not a stratadem thermo.csv."""
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "energy_ratio.py")
spec = importlib.util.spec_from_file_location("energy_ratio", SCRIPT)
er = importlib.util.module_from_spec(spec)
spec.loader.exec_module(er)

HEADER = "step,time_s,slip_m,stage,elements,kinetic_to_elastic\n"


def write(folder, rows):
    path = os.path.join(folder, "thermo.csv")
    with open(path, "w") as f:
        f.write(HEADER + "".join(rows))
    return path


class EnergyRatio(unittest.TestCase):
    def test_takes_fault_rows_past_the_start_up_slip(self):
        with tempfile.TemporaryDirectory() as d:
            write(d, ["1,0,0,settle,10,9.0\n",  # not the fault stage
                      "2,1,10,fault,10,5.0\n",  # before 20 m
                      "3,2,20,fault,10,0.1\n", "4,3,30,settle-growth,10,7.0\n",
                      "5,4,40,fault,10,0.3\n", "6,5,50,fault,10,0.2\n"])
            self.assertEqual(er.loading_ratios(os.path.join(d, "thermo.csv"), 20.0), [0.1, 0.3, 0.2])

    def test_quantiles_by_hand(self):
        s = er.summary([4.0, 1.0, 3.0, 2.0, 5.0])
        self.assertEqual((s["rows"], s["median"], s["max"]), (5, 3.0, 5.0))
        self.assertAlmostEqual(s["p95"], 4.8, places=12)  # position 0.95 * 4 = 3.8 between 4 and 5

    def test_cli_prints_a_row_per_run_and_refuses_other_files(self):
        with tempfile.TemporaryDirectory() as d:
            write(d, ["1,0,25,fault,10,0.5\n", "2,1,30,fault,10,1.5\n"])
            out = subprocess.run([sys.executable, SCRIPT, d], capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertIn("| 2 | 1.0000 | 1.4500 | 1.5000 |", out.stdout)
            bad = os.path.join(d, "other.csv")
            with open(bad, "w") as f:
                f.write("a,b\n1,2\n")
            out = subprocess.run([sys.executable, SCRIPT, bad], capture_output=True, text=True)
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("no column kinetic_to_elastic, slip_m, stage", out.stderr)
            out = subprocess.run([sys.executable, SCRIPT, d, "--from-slip", "100"], capture_output=True, text=True)
            self.assertNotEqual(out.returncode, 0)
            self.assertIn("no fault-stage row past 100 m", out.stderr)


if __name__ == "__main__":
    unittest.main()
