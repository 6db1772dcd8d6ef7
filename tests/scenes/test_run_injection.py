#!/usr/bin/python3
"""tools/studies/run_injection.py's bookkeeping on hand-made run folders (no LAMMPS needed).

What a rerun of the same command does with the folder it finds: a finished run that reached
its own t_inject and is asked for a longer one is continued (asks_for_longer), unless it has
no restart file to continue from: then the command stops with a message that names the
folder and says what to do, and runs nothing (the lmp given does not exist, so any attempt to
run it would fail differently). A run that its stop criterion ended is done whatever
t_inject is asked for; an unfinished log is never done.

Usage: test_run_injection.py [unittest options]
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


def finished_log(t_inject, stopped_at, dt=1e-5):
    """The lines of an injection log that ran to stopped_at of t_inject and ended."""
    return (f"cfddem: param dt {dt} every 10\n"
            f"cfddem: param stopped_at {stopped_at} t_inject {t_inject}\n"
            "cfddem: result bonds intact 100 of 100 at the start of injection\n"
            "Total wall time: 0:00:10\n")


class Bookkeeping(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name
        open(os.path.join(self.out, "bonded.restart"), "w").close()

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        with open(os.path.join(self.out, name), "w") as f:
            f.write(text)

    def test_run_that_reached_its_end_is_continued_only_when_asked_for_longer(self):
        self.write("log.inject.1", finished_log(0.05, 0.05))
        log = os.path.join(self.out, "log.inject.1")
        self.assertTrue(run_injection.finished(log))
        self.assertFalse(run_injection.asks_for_longer(log, 0.05))
        self.assertFalse(run_injection.asks_for_longer(log, None))
        self.assertTrue(run_injection.asks_for_longer(log, 0.1))
        self.assertTrue(run_injection.injection_done(self.out, 0.05))
        self.assertFalse(run_injection.injection_done(self.out, 0.1))

    def test_run_ended_by_its_stop_criterion_is_done(self):
        self.write("log.inject.1", finished_log(0.05, 0.03))
        self.assertTrue(run_injection.injection_done(self.out, 0.1))
        self.assertTrue(run_injection.injection_done(self.out, None))

    def test_unfinished_log_is_not_done(self):
        self.write("log.inject.1", finished_log(0.05, 0.05).replace("Total wall time: 0:00:10\n", ""))
        self.assertFalse(run_injection.injection_done(self.out, 0.05))

    def test_logs_in_order_of_their_number(self):
        for n in (10, 2, 1):
            self.write(f"log.inject.{n}", "")
        self.assertEqual([os.path.basename(p) for p in run_injection.injection_logs(self.out)],
                         ["log.inject.1", "log.inject.2", "log.inject.10"])

    def test_longer_run_without_restart_file_stops_with_a_message(self):
        self.write("log.inject.1", finished_log(0.05, 0.05))
        missing = os.path.join(self.out, "no_such_lmp")
        err = io.StringIO()
        with contextlib.redirect_stdout(io.StringIO()), self.assertRaises(SystemExit) as stop:
            with contextlib.redirect_stderr(err):
                run_injection.main(["--out", self.out, "--lmp", missing,
                                    "--inject-var", "t_inject", "0.1"])
        message = str(stop.exception.code)
        self.assertIn(self.out, message)
        self.assertIn("no restart file", message)
        self.assertIn("t_inject 0.1 s", message)
        self.assertIn("remove its log.inject.*", message)
        # nothing was run or removed
        self.assertEqual(os.listdir(self.out).count("log.inject.1"), 1)
        self.assertFalse(any(n.startswith("log.inject.2") for n in os.listdir(self.out)))


if __name__ == "__main__":
    unittest.main()
