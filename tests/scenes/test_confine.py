#!/usr/bin/python3
"""The injection scene's confinement (in.injection -var confine, in.sample), run through the
sample's preparation at scale 0.1 (447 grains, a few seconds): the stress each servo wall
holds at the end of each stage, read from the log's thermo rows, is the target that stage
gives it (the walls follow their targets within a few per cent here; checked within 10 %).

- confine anisotropic: sigma1 = 2 sigma3 on xlo from the compaction on, sigma3 on ylo/yhi.
- confine bonded: sigma3 on every wall while the unbonded packing compacts and settles; after
  bonding, xlo is raised linearly from sigma3 to sigma1 over n_load steps (halfway through it
  holds 1.5 sigma3), then holds sigma1 while the sample relaxes.

Usage: test_confine.py LMP_CFDDEM [unittest options]
"""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import injection_scene  # noqa: E402

LMP = None
SIGMA3 = 1000.0
SETTINGS = [("stage", "prepare"), ("scale", 0.1), ("sigma3", SIGMA3), ("n_compact", 4000),
            ("rest_chunk", 1000), ("rest_max", 2000), ("n_load", 2000)]


def stages(log_path):
    """[(what came before the run, [thermo rows as dicts])] of each run in the log; what came
    before is the last command of the input echoed before the run's thermo header that
    changed a wall (fix_modify sxlo ...), else ''."""
    runs, marker, header, rows = [], "", None, None
    with open(log_path, errors="replace") as f:
        for line in f:
            words = line.split()
            if line.startswith("fix_modify sxlo sigma"):
                marker = line.strip()
            elif words[:1] == ["Step"]:
                header, rows = words, []
            elif header is not None and words[:2] == ["Loop", "time"]:
                runs.append((marker, rows))
                header, rows, marker = None, None, ""
            elif header is not None and len(words) == len(header) and words[0].isdigit():
                rows.append(dict(zip(header, map(float, words))))
    return runs


class Confine(unittest.TestCase):
    def prepare(self, confine):
        with tempfile.TemporaryDirectory() as out:
            injection_scene.run(LMP, out, SETTINGS + [("confine", confine)], timeout=300)
            return stages(os.path.join(out, "log.lammps"))

    def assert_holds(self, row, walls, what):
        for wall, target in walls.items():
            self.assertAlmostEqual(row[f"f_{wall}[2]"] / target, 1.0, delta=0.1,
                                   msg=f"{what}: {wall} holds {row[f'f_{wall}[2]']:.1f} Pa, target {target:g} Pa")

    def test_anisotropic_holds_sigma1_from_the_compaction_on(self):
        runs = self.prepare("anisotropic")
        self.assertGreaterEqual(len(runs), 3)
        self.assertFalse(any(m for m, _ in runs), "no wall target changes under confine anisotropic")
        walls = {"sxlo": 2 * SIGMA3, "sylo": SIGMA3, "syhi": SIGMA3}
        self.assert_holds(runs[0][1][-1], walls, "end of the compaction")
        self.assert_holds(runs[-1][1][-1], walls, "end of the preparation")

    def test_bonded_compacts_under_sigma3_then_ramps_xlo_to_sigma1(self):
        runs = self.prepare("bonded")
        iso = {"sxlo": SIGMA3, "sylo": SIGMA3, "syhi": SIGMA3}
        self.assert_holds(runs[0][1][-1], iso, "end of the compaction")
        ramps = [k for k, (m, _) in enumerate(runs) if m == "fix_modify sxlo sigma v_sigma1_load"]
        self.assertEqual(len(ramps), 1, "one run ramps xlo")
        k = ramps[0]
        self.assert_holds(runs[k - 1][1][-1], iso, "before the ramp (bonded, settled)")
        rows = runs[k][1]
        self.assertEqual(rows[-1]["Step"] - rows[0]["Step"], 2000, "the ramp lasts n_load steps")
        half = [r for r in rows if r["Step"] - rows[0]["Step"] == 1000]
        self.assertEqual(len(half), 1)
        self.assert_holds(half[0], {"sxlo": 1.5 * SIGMA3, "sylo": SIGMA3, "syhi": SIGMA3}, "halfway through the ramp")
        self.assert_holds(rows[-1], {"sxlo": 2 * SIGMA3, "sylo": SIGMA3, "syhi": SIGMA3}, "end of the ramp")
        self.assertEqual(runs[k + 1][0], f"fix_modify sxlo sigma {2 * SIGMA3:g}", "then xlo holds sigma1")
        self.assert_holds(runs[-1][1][-1], {"sxlo": 2 * SIGMA3, "sylo": SIGMA3, "syhi": SIGMA3},
                          "end of the preparation")


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        sys.exit("usage: test_confine.py LMP_CFDDEM [unittest options]")
    LMP = os.path.abspath(sys.argv.pop(1))
    unittest.main()
