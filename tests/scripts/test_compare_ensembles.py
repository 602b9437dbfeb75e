#!/usr/bin/python3
"""Checks scripts/compare_ensembles.py: its Student t quantile against printed tables, its Welch interval
against a hand calculation, and its table (labels and units from the file's definitions, the interface-slip
rows only where every file defines them) and errors on a small synthetic ensemble.json."""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "compare_ensembles.py")
spec = importlib.util.spec_from_file_location("compare_ensembles", SCRIPT)
ce = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ce)


def ensemble(breach_values):
    vals = [v for v in breach_values if v is not None]
    n = len(vals)
    mean = sum(vals) / n
    sd = (sum((v - mean) ** 2 for v in vals) / (n - 1)) ** 0.5
    s = {"n": n, "mean": mean, "sd": sd, "ci95": [mean - 1, mean + 1], "values": breach_values}
    definitions = {key: {"unit": "m" if key == "breach_slip_m" else "u", "description": f"what {key} is"}
                   for _, key, _ in ce.ROWS}
    return {"format": "stratadem-ensemble-1", "summary": {"breach_slip_m": s}, "at_slip": [],
            "definitions": definitions}


class CompareEnsembles(unittest.TestCase):
    def test_t_quantile_matches_tables(self):
        # two-sided 95% points of Student's t (any printed table)
        for dof, t in [(1, 12.7062), (2, 4.3027), (7, 2.3646), (30, 2.0423), (1000, 1.9623)]:
            self.assertAlmostEqual(ce.t_quantile_975(dof), t, places=4)

    def test_welch_by_hand(self):
        # a: mean 3.1, var 3.05; b: mean 40/6 = 6.667, var 7.8667; se^2 = 3.05/5 + 7.8667/6 = 0.61 + 1.3111;
        # dof = se^4 / (0.61^2/4 + 1.3111^2/5) = 8.4488, t(0.975, 8.4488) = 2.2848 -> half-width 3.1669
        d, lo, hi = ce.welch([1, 2, 3, 4, 5.5], [3, 4, 6, 8, 9, 10])
        self.assertAlmostEqual(d, 40 / 6 - 3.1, places=12)
        self.assertAlmostEqual(hi - d, 3.1669, places=3)
        self.assertAlmostEqual(d - lo, hi - d, places=12)
        self.assertIsNone(ce.welch([1.0], [2.0, 3.0]))

    def test_paired_by_hand(self):
        # per-seed differences 1, 2, 2 (the seed where a has no value is left out): mean 5/3, sd sqrt(1/3),
        # se 1/3, t(0.975, 2) = 4.3027 -> half-width 1.4342
        m, lo, hi, n = ce.paired([1, None, 2, 3], [2, 7, 4, 5])
        self.assertEqual(n, 3)
        self.assertAlmostEqual(m, 5 / 3, places=12)
        self.assertAlmostEqual(hi - m, 1.4342, places=4)
        self.assertAlmostEqual(m - lo, hi - m, places=12)
        self.assertIsNone(ce.paired([1, None], [2, 3]))

    def test_table_and_errors(self):
        with tempfile.TemporaryDirectory() as tmp:
            a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b.json")
            os.mkdir(a)
            with open(os.path.join(a, "ensemble.json"), "w") as f:
                json.dump(ensemble([500, 600, None, 700]), f)
            with open(b, "w") as f:
                json.dump(ensemble([900, 1000, 1100]), f)
            out = subprocess.run([sys.executable, SCRIPT, "--pair", "A:B", "A=" + a, "B=" + b],
                                 capture_output=True, text=True, check=True).stdout
            self.assertIn("| breach_slip_m (m) | 600 ± 100 (599–601), n 3 | 1e+03 ± 100 (999–1e+03), n 3 |", out)
            self.assertIn("| max_limb_dip_p95_deg at 250 m (u) | – | – |", out)
            self.assertIn("* `breach_slip_m` (m): what breach_slip_m is", out)
            # Welch only: the synthetic files carry no seeds, which count as the same; paired needs 2 pairs
            self.assertRegex(out, r"\| breach_slip_m \(m\) \| 400 \([0-9.]+–[0-9.]+\) \| yes \| 400 \([0-9.]+–[0-9.]+\), 2 \| yes \|")
            bad = subprocess.run([sys.executable, SCRIPT, "--pair", "A:C", "A=" + a],
                                 capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("A:C", bad.stderr)
            lacking = ensemble([900, 1000])
            del lacking["definitions"]["widening_fit_slope"]
            with open(b, "w") as f:
                json.dump(lacking, f)
            bad = subprocess.run([sys.executable, SCRIPT, "A=" + a, "B=" + b], capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn(b, bad.stderr)
            self.assertIn("'widening_fit_slope'", bad.stderr)
            # the interface-slip rows are shown only where every file defines them, and lacking them is no error
            self.assertIn("| interface_up_dip_slip_m at 250 m (u) |", out)
            plain = ensemble([900, 1000])
            for key in [k for k in plain["definitions"] if k.startswith("interface_")]:
                del plain["definitions"][key]
            with open(b, "w") as f:
                json.dump(plain, f)
            out = subprocess.run([sys.executable, SCRIPT, "A=" + a, "B=" + b],
                                 capture_output=True, text=True, check=True).stdout
            self.assertIn("| breach_slip_m (m) |", out)
            self.assertNotIn("interface_", out)
            with open(b, "w") as f:
                json.dump({"format": "other"}, f)
            bad = subprocess.run([sys.executable, SCRIPT, "B=" + b], capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("stratadem-ensemble-1", bad.stderr)


if __name__ == "__main__":
    unittest.main()
