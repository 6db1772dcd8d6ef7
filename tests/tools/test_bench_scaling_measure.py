#!/usr/bin/python3
"""tools/bench_scaling.py's measure(): with --repeat, each kind of run is the repeat with the
least CPU time per step (the steadier figure on a shared machine), and it reports that run's
wall time, CPU time and particle count, not another repeat's. lmp_cfddem is replaced by canned
measurements in bench_coupling.run's layout (no LAMMPS needed).

Usage: test_bench_scaling_measure.py [unittest options]
"""
import argparse
import contextlib
import io
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))  # the repository root: the `tools` package
from tools import bench_scaling  # noqa: E402


def timing(wall, cpu, particles):
    """A tuple as bench_coupling.run returns it: wall s/step, particles, fix timing text,
    Modify s/step, neighbor builds, Pair s/step, CPU s/step."""
    return (wall, particles, "", 0.1 * wall, 3, 0.5 * wall, cpu)


class Measure(unittest.TestCase):
    def test_the_repeat_with_the_least_cpu_time_counts(self):
        # per kind three repeats: the fastest wall time is not the least CPU time
        canned = {"dem": [timing(0.0030, 0.0029, 1000), timing(0.0020, 0.0019, 1000),
                          timing(0.0018, 0.0021, 1000)],
                  "coupled": [timing(0.0050, 0.0031, 1000), timing(0.0041, 0.0040, 1000),
                              timing(0.0045, 0.0030, 1000)]}
        calls = []

        def fake_run(lmp, nprocs, text, work, name):
            kind = "dem" if "_dem_" in name else "coupled"
            rep = int(name.rsplit("_", 1)[1])
            calls.append((kind, rep, nprocs))
            return canned[kind][rep]

        saved = bench_scaling.run
        bench_scaling.run = fake_run
        try:
            args = argparse.Namespace(warmup=20, steps=40, every=20, dt=2.5e-5, repeat=3)
            with contextlib.redirect_stdout(io.StringIO()):
                out = bench_scaling.measure("lmp", 0.1, 2, args, "/tmp")
        finally:
            bench_scaling.run = saved
        self.assertEqual(len(calls), 6)
        self.assertTrue(all(n == 2 for _, _, n in calls))
        # (wall, CPU, particles) of the repeat with the least CPU time
        self.assertEqual(out["DEM only"], (0.0020, 0.0019, 1000))
        self.assertEqual(out["coupled"], (0.0045, 0.0030, 1000))


if __name__ == "__main__":
    unittest.main()
