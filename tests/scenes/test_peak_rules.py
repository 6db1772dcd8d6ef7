#!/usr/bin/python3
"""The peak rules of tools/analysis/groups.py at their edges, on hand-made series (no LAMMPS).

- A maximum held over several rows (thermo prints a few digits, so a flat top repeats the
  same number) peaks at the first of them: t_peak is when the pressure got there.
- Two equal first values are no start-up spike: the pressure did not fall.
- The fracture rule counts the bonds broken up to and including the row at which the
  pressure is first 5 % below its maximum: bonds that break at that row make it a fracture
  peak.

Usage: test_peak_rules.py [unittest options]
"""
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))  # the repository root: the `tools` package
from tools.analysis import groups  # noqa: E402


class Log:
    """The parts of a SceneLog that fracture_peak reads: thermo columns and times."""

    def __init__(self, times, **columns):
        self.times = list(times)
        self.columns = {name: list(v) for name, v in columns.items()}

    def time(self):
        return self.times

    def column(self, name):
        return self.columns[name]

    def has(self, name):
        return name in self.columns


T = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]


class Peak(unittest.TestCase):
    def test_a_flat_top_peaks_at_its_first_row(self):
        r = groups.peak_analysis([100.0, 300.0, 500.0, 500.0, 500.0, 470.0, 400.0], T)
        self.assertEqual((r["value"], r["time"], r["row"]), (500.0, 0.2, 2))
        self.assertTrue(r["confirmed"])
        self.assertEqual(r["t_confirmed"], 0.5)

    def test_equal_first_values_are_no_startup_spike(self):
        # the pressure starts at 0 for two rows and then rises: nothing is skipped
        p = [0.0, 0.0, 200.0, 400.0, 300.0]
        self.assertEqual(groups.startup_rows(p), [])
        r = groups.peak_analysis(p, T[:5])
        self.assertIsNone(r["startup"])
        self.assertEqual((r["value"], r["time"]), (400.0, 0.3))
        # a series that starts flat at its largest value peaks at its first row
        r = groups.peak_analysis([900.0, 900.0, 800.0, 700.0], T[:4])
        self.assertEqual((r["value"], r["time"], r["startup"]), (900.0, 0.0, None))

    def test_a_startup_spike_is_still_skipped(self):
        p = [5000.0, 1000.0, 300.0, 800.0, 1500.0, 1400.0, 1000.0]
        self.assertEqual(groups.startup_rows(p), [0, 1])
        r = groups.peak_analysis(p, T)
        self.assertEqual((r["value"], r["time"], r["startup"]), (1500.0, 0.4, (5000.0, 0.0)))


class FractureRule(unittest.TestCase):
    P = [100.0, 300.0, 500.0, 490.0, 480.0, 470.0, 400.0]    # 5 % below 500 first at t = 0.5

    def test_bonds_breaking_at_the_confirming_row_make_a_fracture_peak(self):
        log = Log(T, v_p_inlet=self.P, v_bonds_broken=[0, 0, 0, 0, 0, 3, 8])
        pk = groups.fracture_peak(log)
        self.assertTrue(pk["confirmed"])
        self.assertEqual(pk["t_confirmed"], 0.5)
        self.assertFalse(pk["without_breakage"])

    def test_bonds_breaking_only_after_it_give_no_peak(self):
        log = Log(T, v_p_inlet=self.P, v_bonds_broken=[0, 0, 0, 0, 0, 0, 8])
        pk = groups.fracture_peak(log)
        self.assertFalse(pk["confirmed"])
        self.assertIsNone(pk["t_confirmed"])
        self.assertTrue(pk["without_breakage"])

    def test_bonds_broken_before_the_injection_do_not_count(self):
        # 5 bonds broken at the first row (the wellbore's opening): none by the injection
        log = Log(T, v_p_inlet=self.P, v_bonds_broken=[5, 5, 5, 5, 5, 5, 9])
        self.assertTrue(groups.fracture_peak(log)["without_breakage"])

    def test_nan_rows_are_skipped(self):
        p = [math.nan, 300.0, 500.0, 490.0, math.nan, 470.0, 400.0]
        log = Log(T, v_p_inlet=p, v_bonds_broken=[0, 0, 0, 0, 0, 2, 2])
        pk = groups.fracture_peak(log)
        self.assertTrue(pk["confirmed"])
        self.assertEqual((pk["value"], pk["time"], pk["t_confirmed"]), (500.0, 0.2, 0.5))


if __name__ == "__main__":
    unittest.main()
