#!/usr/bin/python3
"""The injection scene run to its fracture peak and stopped by its stop criterion.

The reduced scene at scale 0.15 (about 2150 bonded particles, sigma3 1000 Pa, guar, a step
start) injected at U = 0.1431 m/s, fast enough that the inlet pressure peaks within a tenth of
a second and falls while bonds break (at 7e-2 m/s, used before, it levels off about 10 % below
its peak, 9.3-9.9 % with the servo walls following the sample: too close to the criterion). Asserted from the run itself, never from the paper's
numbers: the run stops by the criterion (the pressure stayed 10 % below its running maximum
for a whole window with bonds broken) before the end of t_inject; the analysis finds a
confirmed peak (a maximum followed by a 5 % drop), apart from the start-up spike of the step
start; the spike is larger than the peak and the scene's printed P_peak leaves it out (it
agrees with the analysis, which reads the thermo rows); the injection broke bonds, the first
before the run stopped; the last pressure lies at least 10 % below the peak; broken bonds
never decrease.

Usage: test_injection_peak.py LMP_CFDDEM [-var NAME VALUE ...]   (extra pairs for variables the
test does not set itself: mutation checks)
(unittest options after the pairs)
"""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, ROOT)  # the repository root: the `tools` package
from tools.analysis import groups  # noqa: E402
from tools.analysis.scene_log import SceneLog  # noqa: E402
import injection_scene  # noqa: E402

T_INJECT = 1.0
LMP, EXTRA = None, []


class InjectionPeak(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        tmp = cls.tmp.name
        log_path = os.path.join(tmp, "log.lammps")
        pairs = [("scale", "0.15"), ("U", "0.1431"), ("t_inject", str(T_INJECT)),
                 ("stop_drop", "0.1"), ("stop_hold", "0.03"), ("dump_every", "1000000000")]
        injection_scene.run(LMP, tmp, pairs + list(zip(EXTRA[1::3], EXTRA[2::3])))
        cls.log = SceneLog(log_path)
        cls.r = groups.analyse(cls.log)
        cls.stopped = cls.log.param("stopped_at")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_stop_criterion_ended_the_injection_early(self):
        self.assertIsNotNone(self.stopped)
        self.assertLess(self.stopped, 0.9 * T_INJECT)

    def test_a_confirmed_peak_apart_from_the_larger_startup_spike(self):
        r = self.r
        self.assertTrue(r["peak_confirmed"], f"P_peak {r['P_peak']:.1f} Pa at {r['t_peak']:.4g} s")
        self.assertIsNotNone(r["startup"])
        self.assertGreater(r["startup"][0], r["P_peak"])

    def test_printed_peak_leaves_the_spike_out(self):
        printed = self.log.result("P_peak")
        self.assertLess(abs(printed / self.r["P_peak"] - 1), 2e-3,
                        f"printed {printed:.1f} Pa, analysis {self.r['P_peak']:.1f} Pa")

    def test_bonds_broke_before_the_stop_and_never_heal(self):
        self.assertGreaterEqual(self.r.get("bonds_broken", 0), 1)
        tb = self.r["t_first_break"]
        self.assertIsNotNone(tb)
        self.assertLess(tb, self.stopped)
        b = [v for v in self.log.column("v_bonds_broken") if v == v]
        self.assertTrue(all(b2 >= b1 for b1, b2 in zip(b, b[1:])))

    def test_the_last_pressure_lies_10_percent_below_the_peak(self):
        p = self.log.column("v_p_inlet")
        self.assertLessEqual(p[-1], 0.9 * self.r["P_peak"])


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    LMP = os.path.abspath(sys.argv.pop(1))
    while len(sys.argv) > 3 and sys.argv[1] == "-var":
        EXTRA += sys.argv[1:4]
        del sys.argv[1:4]
    unittest.main()
