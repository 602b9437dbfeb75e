#!/usr/bin/python3
"""Checks scripts/keep-member on a small synthetic ensemble folder: a finished, analysed member is copied into
docs/ensembles/data/NAME/seed-N/ under STRATADEM_KEEP_ROOT with its files xz-compressed byte for byte, a new
NAME gets its args from ensemble.json without the output.* options; a member that has not finished, one that
is not analysed, and a seed already kept are refused with exit status 2 and nothing written."""
import json
import lzma
import os
import shutil
import subprocess
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "keep-member")
ANALYSES = ("metrics", "interface_slip", "cover_faults", "growth_faults")


def make_ensemble(root, seed=3, last_line="done: 1500 m of slip"):
    ens = os.path.join(root, "ens")
    member = os.path.join(ens, "members", f"seed-{seed}")
    os.makedirs(member)
    with open(os.path.join(ens, "ensemble.json"), "w") as f:
        json.dump({"scene": "experiments/fault_fold/flexural_slip_weak_growth.toml",
                   "overrides": ["fault_fold.resolution=paper", "output.checkpoint_every_wall=600",
                                 "neighbour.skin=5"]}, f)
    with open(os.path.join(member, "log.txt"), "w") as f:
        f.write("stage one\n" + last_line + "\n")
    with open(os.path.join(member, "config.resolved.toml"), "w") as f:
        f.write("[scene]\nseed = %d\n" % seed)
    for name in ANALYSES:
        with open(os.path.join(member, name + ".json"), "w") as f:
            json.dump({"what": name, "values": list(range(50))}, f)
    return ens, member


def keep(ens, seed, name, root, *extra):
    env = dict(os.environ, STRATADEM_KEEP_ROOT=root)
    return subprocess.run(["bash", SCRIPT, ens, str(seed), name, *extra], env=env, capture_output=True, text=True)


class KeepMember(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.root = os.path.join(self.tmp, "repo")
        os.makedirs(self.root)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def data(self, *parts):
        return os.path.join(self.root, "docs", "ensembles", "data", *parts)

    def test_keeps_a_finished_member(self):
        ens, member = make_ensemble(self.tmp)
        timev = os.path.join(self.tmp, "timev.txt")
        with open(timev, "w") as f:
            f.write("Maximum resident set size (kbytes): 1\n")
        r = keep(ens, 3, "fs_paper", self.root, "--time-v", timev)
        self.assertEqual(r.returncode, 0, r.stderr)
        dest = self.data("fs_paper", "seed-3")
        for name in ANALYSES:
            with lzma.open(os.path.join(dest, name + ".json.xz"), "rb") as f, \
                    open(os.path.join(member, name + ".json"), "rb") as g:
                self.assertEqual(f.read(), g.read(), name)
        for name in ("log.txt", "config.resolved.toml"):
            with open(os.path.join(dest, name)) as f, open(os.path.join(member, name)) as g:
                self.assertEqual(f.read(), g.read())
        with open(os.path.join(dest, "time-v.txt")) as f:
            self.assertIn("resident", f.read())
        with open(self.data("fs_paper", "args")) as f:
            self.assertEqual(f.read().split("\n"), ["experiments/fault_fold/flexural_slip_weak_growth.toml",
                                                    "--set", "fault_fold.resolution=paper",
                                                    "--set", "neighbour.skin=5", ""])
        self.assertEqual([e for e in os.listdir(self.data()) if e.startswith(".keep")], [])
        # the same seed again: refused, the kept copy untouched
        before = os.stat(os.path.join(dest, "metrics.json.xz")).st_mtime_ns
        again = keep(ens, 3, "fs_paper", self.root)
        self.assertEqual(again.returncode, 2)
        self.assertIn("exists already", again.stderr)
        self.assertEqual(os.stat(os.path.join(dest, "metrics.json.xz")).st_mtime_ns, before)

    def assert_refused(self, ens, message):
        r = keep(ens, 3, "fs_paper", self.root)
        self.assertEqual(r.returncode, 2)
        self.assertIn(message, r.stderr)
        self.assertFalse(os.path.exists(self.data("fs_paper")))

    def test_refuses_an_unfinished_member(self):
        ens, _ = make_ensemble(self.tmp, last_line="fault stage: 800 m of slip")
        self.assert_refused(ens, "has not finished")

    def test_refuses_a_member_not_analysed(self):
        ens, member = make_ensemble(self.tmp)
        os.remove(os.path.join(member, "interface_slip.json"))
        self.assert_refused(ens, "interface_slip.json missing")

    def test_refuses_bad_arguments(self):
        ens, _ = make_ensemble(self.tmp)
        for args in ([0, "fs"], [3, "a/b"], [3, "fs", "--colour"]):
            r = keep(ens, *args[:2], self.root, *args[2:])
            self.assertEqual(r.returncode, 2, args)
            self.assertIn("keep-member:", r.stderr)
        self.assertFalse(os.path.exists(self.data("fs")))


if __name__ == "__main__":
    unittest.main()
