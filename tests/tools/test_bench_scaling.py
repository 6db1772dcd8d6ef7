#!/usr/bin/python3
"""tools/bench_scaling.py: its table from hand-made measurements (no LAMMPS needed), its
option checks, and, given lmp_cfddem, one tiny end-to-end scan (two scales, one rank) that
must give a row per scale with the lattice's particle count and a PNG.

Usage: test_bench_scaling.py [LMP_CFDDEM] [unittest options]
"""
import contextlib
import io
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))  # the repository root: the `tools` package
from tools import bench_scaling  # noqa: E402
from tools.bench_coupling import grid  # noqa: E402

LMP = None


class Table(unittest.TestCase):
    def test_rows_per_particle_step_and_speed_up(self):
        # scale 0.5: 11250 particles; 1 rank 4 ms wall, 3 ms CPU coupled; 2 ranks 2.5 ms wall,
        # 2 ms CPU per rank
        results = {
            (0.5, 1): {"DEM only": (0.002, 0.0018, 11250), "coupled": (0.004, 0.003, 11250)},
            (0.5, 2): {"DEM only": (0.001, 0.0009, 11250), "coupled": (0.0025, 0.002, 11250)},
        }
        rows = bench_scaling.table(results, [0.5], [1, 2]).splitlines()
        self.assertEqual(len(rows), 3)
        one, two = rows[1].split(), rows[2].split()
        nx, ny = grid(0.5)
        self.assertEqual(int(one[1]), 11250)
        self.assertEqual(int(one[2]), nx * ny)
        # CPU over all ranks per particle-step: 3e-3 / 11250 s = 266.7 ns; 2 x 2e-3 / 11250 = 355.6 ns
        self.assertAlmostEqual(float(one[8]), 3e-3 / 11250 * 1e9, delta=0.06)
        self.assertAlmostEqual(float(two[8]), 2 * 2e-3 / 11250 * 1e9, delta=0.06)
        # coupled over DEM only (wall): 2.0 and 2.5; speed-up from the wall time: 1.0 and 1.6
        self.assertAlmostEqual(float(one[9]), 2.0, places=3)
        self.assertAlmostEqual(float(two[9]), 2.5, places=3)
        self.assertAlmostEqual(float(one[10]), 1.0, places=2)
        self.assertAlmostEqual(float(two[10]), 1.6, places=2)

    def test_bad_options_are_refused_by_name(self):
        for argv, word in ((["--scales", "0"], "--scales"), (["--np", "0"], "--np"),
                           (["--every", "3"], "--every"), (["--dt", "-1"], "--dt"),
                           (["--repeat", "0"], "--repeat"),
                           (["--lmp", "/no/such/lmp"], "--lmp")):
            with self.subTest(argv=argv):
                err = io.StringIO()
                with contextlib.redirect_stderr(err), self.assertRaises(SystemExit):
                    bench_scaling.main(argv)
                self.assertIn(word, err.getvalue())


class EndToEnd(unittest.TestCase):
    def test_tiny_scan(self):
        if LMP is None:
            self.skipTest("no lmp_cfddem given")
        with tempfile.TemporaryDirectory() as tmp:
            png = os.path.join(tmp, "scaling.png")
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                bench_scaling.main(["--lmp", LMP, "--scales", "0.1", "0.15", "--np", "1",
                                    "--warmup", "20", "--steps", "400", "-o", png])
            rows = [line.split() for line in out.getvalue().splitlines()
                    if line.split()[:1] in (["0.1"], ["0.15"])]
            self.assertEqual([r[0] for r in rows], ["0.1", "0.15"])
            # the square lattice of 2 mm spheres fills 0.6 s x 0.3 s
            self.assertEqual(int(rows[0][1]), round(0.06 / 0.002) * round(0.03 / 0.002))
            self.assertEqual(int(rows[1][1]), round(0.09 / 0.002) * round(0.045 / 0.002))
            # (400 steps: LAMMPS's "% CPU use" of a loop shorter than the CPU clock's tick can
            # read 0, which the tool reports as an unmeasured nan)
            for r in rows:
                self.assertGreater(float(r[7]), 0.0)    # coupled CPU ms per step
            self.assertGreater(os.path.getsize(png), 1000)


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        LMP = os.path.abspath(sys.argv.pop(1))
    unittest.main()
