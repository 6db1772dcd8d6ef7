#!/usr/bin/python3
"""The accuracy study's bookkeeping (tools/studies/accuracy.py) on hand-made data with known
answers: the Rayleigh step, the knob cases and their scene variables, the Pareto front, the
choice of each knob's cheapest good setting and the reach of the broken bonds."""
import math
import os
import sys
import unittest

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, ROOT)  # the repository root: the `tools` package
from tools.studies import accuracy as acc  # noqa: E402
from tools.analysis import fracture  # noqa: E402


class RayleighStep(unittest.TestCase):
    def test_paper_material(self):
        # E 1 MPa, nu 0.3, 2650 kg/m^3, r 1 mm: G = E/2.6, pi r sqrt(rho/G)/(0.1631 nu + 0.8766)
        G = 1e6 / 2.6
        expected = math.pi * 1e-3 * math.sqrt(2650 / G) / (0.1631 * 0.3 + 0.8766)
        self.assertAlmostEqual(acc.rayleigh_step(1e-3, 2650, 1e6, 0.3), expected, delta=1e-15)
        self.assertAlmostEqual(expected, 2.82e-4, delta=0.01e-4)
        # it falls as 1/sqrt(E)
        self.assertAlmostEqual(acc.rayleigh_step(1e-3, 2650, 1e8, 0.3), expected / 10, delta=1e-15)


class Cases(unittest.TestCase):
    def test_baseline_once_and_one_knob_at_a_time(self):
        cases = acc.single_knob_cases(["dt", "vf"])
        self.assertEqual(cases[0][0], None)
        names = [acc.case_name(s) for _, _, s in cases]
        self.assertEqual(names[0], "baseline")
        self.assertEqual(len(names), len(set(names)))          # no setting twice
        # dt: 6 values, the baseline's 1e-5 left out; vf: centre only
        self.assertEqual(len(cases), 1 + 5 + 1)
        for knob, value, s in cases[1:]:
            changed = [k for k in acc.BASELINE if s[k] != acc.BASELINE[k]]
            self.assertEqual(changed, [knob])

    def test_every_holds_the_interval(self):
        s = dict(acc.BASELINE, dt=2.5e-5)
        v = dict(acc.scene_vars(s))
        self.assertEqual(v["every"], "4")                      # 1e-4 / 2.5e-5
        self.assertEqual(v["dt"], "2.5e-05")
        s = dict(acc.BASELINE, interval=5e-4)
        self.assertEqual(dict(acc.scene_vars(s))["every"], "50")
        with self.assertRaises(ValueError):                    # 1.5 steps per interval
            acc.scene_vars(dict(acc.BASELINE, dt=2e-5, interval=3e-5))
        with self.assertRaises(ValueError):                    # interval shorter than dt
            acc.scene_vars(dict(acc.BASELINE, dt=1e-4, interval=1e-5))

    def test_names(self):
        self.assertEqual(acc.case_name(dict(acc.BASELINE, picard=(5e-2, 1))), "picard0.05x1")
        self.assertEqual(acc.case_name(dict(acc.BASELINE, vf="centre", cell=0.01)), "cell0.01_vf-centre")


class Pareto(unittest.TestCase):
    def test_front(self):
        pts = [(10, 0.0), (5, 1.0), (6, 2.0), (1, 5.0), (2, 5.0), (1, 6.0)]
        # (6, 2) is beaten by (5, 1); (2, 5) and (1, 6) by (1, 5)
        self.assertEqual(acc.pareto_front(pts), [3, 1, 0])

    def test_ties_stay(self):
        self.assertEqual(acc.pareto_front([(1, 1), (1, 1)]), [0, 1])


class Cheapest(unittest.TestCase):
    def test_choice(self):
        rows = [
            {"knob": "dt", "value": 5e-6, "cpu": 100, "err_ref": 0.0, "confirmed": True},
            {"knob": "dt", "value": 5e-5, "cpu": 20, "err_ref": -0.015, "confirmed": True},
            {"knob": "dt", "value": 1e-4, "cpu": 10, "err_ref": 0.2, "confirmed": True},
            # cheapest of all, within target, but its peak is not confirmed: not taken
            {"knob": "interval", "value": 5e-4, "cpu": 5, "err_ref": 0.001, "confirmed": False},
            {"knob": "interval", "value": 2e-4, "cpu": 30, "err_ref": 0.01, "confirmed": True},
            {"knob": "tol", "value": 1e-4, "cpu": 40, "err_ref": 0.5, "confirmed": True},
            {"knob": None, "value": None, "cpu": 50, "err_ref": None, "confirmed": True},
        ]
        choice = acc.cheapest_within(rows, 0.02)
        self.assertEqual(choice["dt"], 5e-5)
        self.assertEqual(choice["interval"], 2e-4)
        self.assertEqual(choice["tol"], acc.BASELINE["tol"])   # none within: the baseline's


class Reach(unittest.TestCase):
    def test_reach_of_the_particles_that_lost_bonds(self):
        first = {1: (0.10, 0.05, 0), 2: (0.12, 0.05, 1), 3: (0.14, 0.05, 0), 4: (0.0, 0.05, 0)}
        # 1 loses a bond at 0.05 m from the mouth (0.15, 0.05); 2 keeps its count; 4 is far
        # but loses none; 3 loses two
        last = {1: (0.10, 0.05, 1), 2: (0.0, 0.05, 1), 3: (0.14, 0.08, 2), 4: (0.0, 0.05, 0)}
        r = fracture.broken_reach(first, last, 0.15, 0.05, 0.01)
        self.assertAlmostEqual(r, 0.05 - 0.01, places=12)
        self.assertEqual(fracture.broken_reach(first, first, 0.15, 0.05, 0.01), 0.0)

    def test_cavity_of_removed_grains_and_the_mechanism(self):
        # touching grains (r 1 mm) on a square lattice in a 0.1 x 0.06 m box; the wellbore
        # mouth at (0.1, 0.03) with half-width 5 mm. The grains within R0 = 6 mm of the mouth
        # removed, then those within R1 = 20 mm: the nearest grains left lie between R and
        # R + 2 sqrt(2) r from the mouth, and each closes 1.2 r around its centre, so the
        # grain-free region lies between the half-discs of radius R - 1.2 r and R + 1.7 r.
        r = 1e-3
        gx, gy = np.meshgrid(np.arange(r, 0.1, 2 * r), np.arange(r, 0.06, 2 * r))
        gx, gy = gx.ravel(), gy.ravel()
        box = (0.0, 0.1, 0.0, 0.06)

        def cleared(R):
            keep = np.hypot(gx - 0.1, gy - 0.03) > R
            return fracture.cavity_area(gx[keep], gy[keep], np.full(keep.sum(), r), box,
                                        0.1, 0.03, 0.005, 0.05)
        a0, a1 = cleared(0.006), cleared(0.02)
        for area, R in ((a0, 0.006), (a1, 0.02)):
            self.assertLess(area, 0.5 * math.pi * (R + 1.7 * r) ** 2)
            self.assertGreater(area, 0.5 * math.pi * (R - 1.2 * r) ** 2)
        # a packing without a hole at the mouth has no cavity (the interstices stay closed)
        self.assertEqual(fracture.cavity_area(gx, gy, np.full(len(gx), r), box, 0.1, 0.03,
                                              0.005, 0.05), 0.0)
        self.assertEqual(fracture.mechanism_of(0.3), "grain displacement")
        self.assertEqual(fracture.mechanism_of(0.2), "infiltration")
        self.assertIsNone(fracture.mechanism_of(None))

    def test_direction_and_elongation_of_the_broken_zone(self):
        # points on a line from the mouth (0, 0) at 30 deg: angle 30, elongation infinite
        line = [(-t * math.cos(math.radians(30)), t * math.sin(math.radians(30)))
                for t in (0.01, 0.02, 0.04)]
        angle, el = fracture.shape(line, 0.0, 0.0)
        self.assertAlmostEqual(angle, 30.0, places=9)
        self.assertEqual(el, float("inf"))
        # a rectangle of points 3 long along y, 1 along x, centred on the mouth: 90 deg, 3
        box = [(sx * 0.01, sy * 0.03) for sx in (-1, 1) for sy in (-1, 1)]
        angle, el = fracture.shape(box, 0.0, 0.0)
        self.assertAlmostEqual(angle, 90.0, places=9)
        self.assertAlmostEqual(el, 3.0, places=9)
        self.assertEqual(fracture.shape(box[:2], 0.0, 0.0), (None, None))


if __name__ == "__main__":
    unittest.main()
