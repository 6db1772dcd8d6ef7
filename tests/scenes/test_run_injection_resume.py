#!/usr/bin/python3
"""What tools/studies/run_injection.py runs on a rerun, on hand-made run folders: lmp_cfddem is
replaced by a stand-in that records each command's variables and writes the log the run would
end with (no LAMMPS needed).

- An interrupted injection with both restart files and the scene's state file continues from
  the newer restart file (by modification time, whichever of a and b it is).
- Restart files without the state file (the scene writes it with them; without it the scene
  cannot continue): the injection is run anew and all its old logs go (else the analysis
  would read the new run followed by an old attempt's log).
- A log that ends with LAMMPS's "Total wall time" but without the injection's result lines
  (the run stopped before the injection finished) is not a finished run.
- A run that ended at its last DEM step before t_inject (stopped_at within 1.5 DEM steps of
  it, as the scene reports it) reached its end: asked for a longer t_inject, it is continued.

Usage: test_run_injection_resume.py [unittest options]
"""
import contextlib
import io
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))  # the repository root: the `tools` package
from tools.studies import run_injection  # noqa: E402
from test_run_injection import finished_log  # noqa: E402  (the hand-made log of a finished run)


class StandIn:
    """Records run_injection.lammps calls; each writes a finished log of t_inject."""

    def __init__(self):
        self.calls = []

    def __call__(self, args, log, pairs):
        values = dict(pairs)
        self.calls.append((os.path.basename(log), values))
        t = float(values.get("t_inject", "0.05"))
        with open(log, "w") as f:
            f.write(finished_log(t, t))


class Rerun(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name
        self.write("bonded.restart", "")
        self.stand_in = StandIn()
        self.saved = run_injection.lammps, run_injection.groups.analyse, run_injection.groups.report
        run_injection.lammps = self.stand_in
        # the analysis at the end reads thermo columns these logs do not have
        run_injection.groups.analyse = lambda log, k=None: {}
        run_injection.groups.report = lambda r: "analysis"

    def tearDown(self):
        run_injection.lammps, run_injection.groups.analyse, run_injection.groups.report = self.saved
        self.tmp.cleanup()

    def write(self, name, text, mtime=None):
        path = os.path.join(self.out, name)
        with open(path, "w") as f:
            f.write(text)
        if mtime is not None:
            os.utime(path, (mtime, mtime))

    def main(self, *extra):
        with contextlib.redirect_stdout(io.StringIO()):
            return run_injection.main(["--out", self.out, "--lmp", "stand-in", "--k", "1e-8", *extra])

    def interrupted(self):
        """An injection that stopped without its end lines, with both restart files."""
        self.write("log.inject.1", "cfddem: param dt 1e-05 every 10\nStep Time\n")
        self.write("inject.state", "")

    def test_interrupted_run_continues_from_the_newer_restart_file(self):
        for newer, older in (("a", "b"), ("b", "a")):
            with self.subTest(newer=newer):
                for f in os.listdir(self.out):
                    if f.startswith("log.inject") or f.startswith("inject."):
                        os.remove(os.path.join(self.out, f))
                self.stand_in.calls.clear()
                self.interrupted()
                self.write(f"inject.{older}.restart", "", mtime=1_000_000)
                self.write(f"inject.{newer}.restart", "", mtime=2_000_000)
                self.main("--inject-var", "t_inject", "0.05")
                self.assertEqual(len(self.stand_in.calls), 1)
                log, values = self.stand_in.calls[0]
                self.assertEqual(log, "log.inject.2")
                self.assertEqual(values.get("continue"), "yes")
                self.assertEqual(values.get("resume"), os.path.join(self.out, f"inject.{newer}.restart"))

    def test_restart_files_without_the_state_file_run_anew(self):
        # two interrupted attempts: both logs go, the new run is log.inject.1 alone
        self.write("log.inject.1", "cfddem: param dt 1e-05 every 10\nStep Time\n")
        self.write("log.inject.2", "cfddem: param dt 1e-05 every 10\nStep Time\n")
        self.write("inject.a.restart", "")
        self.main("--inject-var", "t_inject", "0.05")
        self.assertEqual(len(self.stand_in.calls), 1)
        log, values = self.stand_in.calls[0]
        self.assertEqual(log, "log.inject.1")
        self.assertNotIn("continue", values)
        self.assertNotIn("resume", values)
        self.assertEqual(sorted(f for f in os.listdir(self.out) if f.startswith("log.inject")), ["log.inject.1"])

    def test_log_with_wall_time_but_no_result_lines_is_not_finished(self):
        self.write("log.inject.1", "cfddem: param dt 1e-05 every 10\nTotal wall time: 0:00:03\n")
        log = os.path.join(self.out, "log.inject.1")
        self.assertFalse(run_injection.finished(log))
        self.assertFalse(run_injection.injection_done(self.out, 0.05))

    def test_run_that_stopped_at_its_last_step_before_t_inject_reached_its_end(self):
        # dt 1e-5 s: the last step 1e-5 s short of t_inject is the end of the run
        self.write("log.inject.1", finished_log(0.05, 0.05 - 1e-5))
        log = os.path.join(self.out, "log.inject.1")
        self.assertTrue(run_injection.asks_for_longer(log, 0.1))
        # three DEM steps short: its stop criterion ended it
        self.write("log.inject.1", finished_log(0.05, 0.05 - 3e-5))
        self.assertFalse(run_injection.asks_for_longer(log, 0.1))
        self.assertTrue(run_injection.injection_done(self.out, 0.1))

    def test_finished_run_asked_for_longer_continues(self):
        self.write("log.inject.1", finished_log(0.05, 0.05))
        self.write("inject.state", "")
        self.write("inject.a.restart", "", mtime=2_000_000)
        self.write("inject.b.restart", "", mtime=1_000_000)
        self.main("--inject-var", "t_inject", "0.1")
        self.assertEqual([c[0] for c in self.stand_in.calls], ["log.inject.2"])
        values = self.stand_in.calls[0][1]
        self.assertEqual((values.get("continue"), values.get("t_inject")), ("yes", "0.1"))
        self.assertEqual(values.get("resume"), os.path.join(self.out, "inject.a.restart"))
        # run again with the same command: done, nothing more is run
        self.main("--inject-var", "t_inject", "0.1")
        self.assertEqual(len(self.stand_in.calls), 1)


if __name__ == "__main__":
    unittest.main()
