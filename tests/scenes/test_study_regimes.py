#!/usr/bin/python3
"""What each of the paper's studies implies about the regime, on the injection scene at the
smallest scale that still reaches a fracture peak within a fraction of a second.

inputs/injection/in.injection at scale 0.15 (about 1800-2200 bonded 2 mm particles), the
sample prepared at rest as the scene does by default (confine bonded), guar, a step start,
injected fast enough (U 0.28 and 0.56 m/s) that the inlet pressure peaks and falls within
0.05 s; the scene's stop criterion ends each run once the pressure has stayed 10 % below its
maximum for 0.03 s with bonds broken. (At U 0.14 m/s this sample breaks a handful of bonds
before a mild maximum and none after: no fracture peak; the unbonded packing loaded with
sigma1 = 2 sigma3, the scene's former default, broke at half these speeds.) Asserted from
the runs, never from the paper's numbers:

  Validation  (sigma3 500 and 1000 Pa): each run has a confirmed peak followed by a drop, and
              most of the bonds the injection broke broke after the peak (the breakage that
              follows fracture initiation, not a slow wear before it); the peak grows with
              sigma3 but less than in proportion (P_peak/sigma3 falls: the bonds' own strength
              adds a part that does not grow with the confining stress).
  Rate        (U 0.28 and 0.56 m/s, one prepared sample): the same per run; the faster
              injection peaks higher (the drag grows with the flux) and sooner.
  Fluids      (guar, Newtonian 3 Pa s, xanthan at U 0.28 m/s, one sample): guar and the
              Newtonian fluid give fracture peaks, and the pressures order as the fluids'
              viscosities at the inlet's shear rates: Newtonian > guar > xanthan (which at this
              speed breaks no more bonds than guar; at this scale it breaks none).
  Modulus     (E 1 MPa at sigma3 1000 Pa and 10 MPa at 1e4 Pa, U 0.28 m/s, 0.05 s): the stiffer
              bed breaks fewer bonds and takes a smaller multiple of sigma3.
  Stiff       (E 1000 MPa, sigma3 1e6 Pa, U 0.28 m/s): the injection breaks no bond, the
              analysis finds no fracture peak (the bed's overshoot after the fluid's start is
              none) and the pressure stays a few per cent of sigma3, where the 1 MPa sample at
              the same speed fractures (Rate).

Usage: test_study_regimes.py LMP_CFDDEM [Validation|Rate|Fluids|Modulus|Stiff ...] [unittest options]
"""
import math
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, ROOT)  # the repository root: the `tools` package
from tools.analysis import groups  # noqa: E402
import injection_scene  # noqa: E402
from tools.analysis.scene_log import SceneLog  # noqa: E402

LMP = None
SCALE = "0.15"


def lmp(out, *pairs):
    """Runs in.injection at this test's scale with -var pairs into folder out; returns the log."""
    injection_scene.run(LMP, out, [("scale", SCALE)] + list(zip(pairs[::2], pairs[1::2])))
    return os.path.join(out, "log.lammps")


def prepare(root, name, *pairs):
    """A bonded sample (the scene's prepare stage) in root/name; returns its restart file."""
    folder = os.path.join(root, name)
    sample = os.path.join(folder, "bonded.restart")
    lmp(folder, "stage", "prepare", "sample", sample, *pairs)
    return sample


def inject(root, name, sample, U, *pairs, t_inject=0.6):
    """The injection of a prepared sample at speed U with the stop criterion; returns
    (analysis of groups.analyse, SceneLog)."""
    folder = os.path.join(root, name)
    log = SceneLog(lmp(folder, "stage", "inject", "sample", sample, "U", U,
                       "t_inject", t_inject, "stop_drop", 0.1, "stop_hold", 0.03,
                       "dump_every", 1000000000, *pairs))
    return groups.analyse(log), log


def injection_rows(log, name):
    """[(t since the injection start, value of column name)] of the injection's thermo rows
    (the rows of earlier stages have no inlet pressure)."""
    t, p, v = log.time(), log.column("v_p_inlet"), log.column(name)
    return [(ti, vi) for ti, pi, vi in zip(t, p, v) if not math.isnan(pi)]


class StudyRuns:
    """Mixed into a study's TestCase: its setUpClass fills cls.tmp (a TemporaryDirectory) and
    cls.runs ({label: (groups.analyse result, SceneLog)}); every run must show a fracture peak."""

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def assert_fracture_peak(self, r, log, what):
        self.assertTrue(r["peak_confirmed"], f"{what}: no confirmed peak: {r}")
        self.assertIsNotNone(log.param("stopped_at"), f"{what}: the stop criterion did not end it")
        broken = r["bonds_broken"]
        self.assertGreater(broken, 0, what)
        # most of the injection's broken bonds broke after the peak
        hist = injection_rows(log, "v_bonds_broken")
        self.assertTrue(hist, f"{what}: no thermo rows with the broken-bond count")
        at_peak = max(b for t, b in hist if t <= r["t_peak"] + 1e-12) - hist[0][1]
        self.assertLess(at_peak, 0.5 * broken,
                        f"{what}: {at_peak} of {broken} bonds broke by the peak at {r['t_peak']} s")

    def test_each_peak_is_a_fracture_peak(self):
        for label, (r, log) in self.runs.items():
            self.assert_fracture_peak(r, log, label)


class Validation(StudyRuns, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.runs = {}
        for s3 in (500, 1000):
            sample = prepare(cls.tmp.name, f"s{s3}", "sigma3", s3)
            cls.runs[f"sigma3 {s3}"] = inject(cls.tmp.name, f"s{s3}_U0.28", sample, 0.28,
                                              "sigma3", s3)

    def test_peak_grows_with_sigma3_less_than_in_proportion(self):
        lo, hi = self.runs["sigma3 500"][0], self.runs["sigma3 1000"][0]
        self.assertGreater(hi["P_peak"], lo["P_peak"])
        self.assertLess(hi["P_peak"] / 1000.0, lo["P_peak"] / 500.0)
        self.assertAlmostEqual(hi["ratio"], hi["P_peak"] / 1000.0, delta=1e-9)


class Rate(StudyRuns, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        sample = prepare(cls.tmp.name, "s1000")
        cls.runs = {f"U {U}": inject(cls.tmp.name, f"U{U}", sample, U) for U in (0.28, 0.56)}

    def test_the_faster_injection_peaks_higher_and_sooner(self):
        slow, fast = self.runs["U 0.28"][0], self.runs["U 0.56"][0]
        self.assertGreater(fast["P_peak"], slow["P_peak"])
        self.assertLess(fast["t_peak"], slow["t_peak"])


class Fluids(StudyRuns, unittest.TestCase):
    """Guar, the Newtonian 3 Pa s fluid and xanthan at one speed (0.28 m/s) into one sample."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        sample = prepare(cls.tmp.name, "s1000")
        cls.runs = {f: inject(cls.tmp.name, f, sample, 0.28, "fluid", f) for f in ("guar", "newtonian")}
        # xanthan does not fracture this sample at this speed (below); a short run shows its level
        cls.xanthan = inject(cls.tmp.name, "xanthan", sample, 0.28, "fluid", "xanthan", t_inject=0.06)

    def test_the_more_viscous_fluid_takes_the_higher_pressure(self):
        # At the inlet's shear rates (well above 10 1/s here) the viscosities order as
        # Newtonian 3 Pa s > guar 11 gdot^-0.59 (3 Pa s at 9 1/s) > xanthan 4.78 gdot^-0.845
        # (below guar's above 0.2 1/s): so do the pressures that drive the same flux.
        newtonian, guar = self.runs["newtonian"][0], self.runs["guar"][0]
        xanthan_max = self.xanthan[1].result("P_max")
        self.assertGreater(newtonian["P_peak"], guar["P_peak"])
        self.assertGreater(guar["P_peak"], xanthan_max)
        self.assertLessEqual(self.xanthan[0]["bonds_broken"], guar["bonds_broken"])


class Modulus(unittest.TestCase):
    """E 1 MPa at sigma3 1000 Pa against E 10 MPa at sigma3 1e4 Pa (the paper raises sigma3
    with E to keep the porosity), both injected at 0.28 m/s for 0.05 s."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.runs = {}
        for E, s3 in ((1e6, 1000), (1e7, 1e4)):
            pairs = ("sigma3", s3, "E", E)
            sample = prepare(cls.tmp.name, f"E{E:g}", *pairs)
            cls.runs[E] = inject(cls.tmp.name, f"E{E:g}_U0.28", sample, 0.28, *pairs, t_inject=0.05)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_stiffer_bed_breaks_less_and_takes_less_pressure_per_sigma3(self):
        # Stiffer grains under ten times the confinement: the same bonds (their strength is the
        # JKR pull-off, which does not depend on E) held by a stress ten times larger, so the
        # same injection breaks fewer of them and its pressure is a smaller multiple of sigma3.
        # (What it tells apart is the pair (E, sigma3) the paper changes together: seen failing
        # with the injection's walls at sigma3 1000 Pa whatever the scene asks, 441 bonds
        # against 32; the grains' E alone left at 1 MPa in the 1e4 Pa sample still passes.)
        soft, stiff = self.runs[1e6], self.runs[1e7]
        self.assertGreater(soft[0]["bonds_broken"], 0)
        self.assertLess(stiff[0]["bonds_broken"], soft[0]["bonds_broken"])
        self.assertLess(stiff[1].result("P_max") / 1e4, soft[1].result("P_max") / 1000.0)


class Stiff(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        pairs = ("sigma3", 1e6, "E", 1e9)
        sample = prepare(cls.tmp.name, "stiff", *pairs)
        cls.r, cls.log = inject(cls.tmp.name, "stiff_U0.28", sample, 0.28, *pairs,
                                t_inject=0.03)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_no_bond_broken_by_the_injection(self):
        self.assertEqual(self.r["bonds_broken"], 0)
        self.assertGreater(self.r["bonds_intact"], 0)
        self.assertEqual(self.r["regime"], "no fracture")
        # no fracture peak: whatever the pressure does after the fluid's start, it is not a peak
        self.assertFalse(self.r["peak_confirmed"])
        self.assertIsNone(self.r["inv_Pi1"])

    def test_pressure_far_below_sigma3(self):
        # the scene's largest pressure over every fluid step after the step start's start-up
        # (the fluid's inertia against a bed at rest, which it leaves out), against sigma3
        p_max = self.log.result("P_max")
        self.assertGreater(p_max, 0.0)
        self.assertLess(p_max / 1e6, 0.05)


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        LMP = os.path.abspath(sys.argv.pop(1))
    if LMP is None:
        sys.exit("usage: test_study_regimes.py LMP_CFDDEM [Validation|Rate|Fluids|Modulus|Stiff ...]")
    unittest.main()
