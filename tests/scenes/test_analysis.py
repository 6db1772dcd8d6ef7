#!/usr/bin/python3
"""Unit tests of tools/analysis on synthetic logs with hand-computed answers.

Numbers are chosen so the hand computation is exact:
  K = 10 Pa s^n, n = 0.5, k = 1e-8 m^2, U = 1e-4 m/s, l = 0.05 m, b = 0.002 m
  Q = U l b = 1e-8 m^3/s, k^(3/2)/Q = 1e-12/1e-8 = 1e-4 s, (1e-4)^0.5 = 1e-2
  Pi1 = (5000/10) 1e-2 = 5,  Pi2 = (1000/10) 1e-2 = 1
  mu = K gdot^(n-1) at gdot = 4 1/s (the peak row): 10/2 = 5 Pa s
  tau2 = mu phi_i U/(l E) = 5 * 0.6 * 1e-4/(0.05 * 1e6) = 6e-9
Permeability: Q = 6e-7 m^3/s, mu = 1e-3 Pa s, L = 0.5 m, A = 6e-4 m^2, dp = 25 Pa:
  k = 6e-7 * 1e-3 * 0.5/(6e-4 * 25) = 2e-8 m^2.
"""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
ANALYSIS = os.path.join(ROOT, "tools", "analysis")
sys.path.insert(0, ROOT)  # the repository root: the `tools` package

import math  # noqa: E402

from tools.analysis import fracture, groups  # noqa: E402
from tools.analysis import permeability  # noqa: E402
from tools.analysis import plot_map  # noqa: E402
from tools.analysis import plot_pressure  # noqa: E402
from tools.analysis.scene_log import LogError, SceneLog, run_timings  # noqa: E402

# Two thermo blocks as LAMMPS writes them: compaction (no fluid columns) then injection.
# The peak (5000 Pa) is in the middle of the second block where v_gdot_inlet = 4.
INJECTION_LOG = """LAMMPS (29 Sep 2021 - Update 2)
print "cfddem: param K ${K} n ${n}"
cfddem: param K 10 n 0.5 fluid guar
cfddem: param U 1e-4 l 0.05 b 0.002 sigma3 1000 E 1e6 k 1e-8
Step Time v_wall
       0            0        0.001
     100        0.001        0.002
Loop time of 1.0 on 1 procs for 100 steps with 10 atoms

cfddem: param phi_i 0.6 t0 0.001
Step Time v_p_inlet v_gdot_inlet v_bonds_intact v_bonds_broken
     100        0.001            0          100          500            0
     200        0.002         3000            9          500            0
     300        0.003         5000            4          490           10
     400        0.004         4000            1          450           50
Loop time of 1.0 on 1 procs for 300 steps with 10 atoms
"""

PERM_LOG = """cfddem: param mu 1e-3 L 0.5 A 6e-4 U 1e-3 E 1e6 sigma3 1000
Step Time v_p_inlet v_q_inlet
       0            0            0            0
      10        0.001         24.9         6e-7
      20        0.002       24.999         6e-7
      30        0.003           25         6e-7
Loop time of 1.0 on 1 procs for 30 steps with 10 atoms
"""


def vti(mu):
    """A 3 x 4 x 1 ImageData (spacing 0.01 m) with cell field mu given as rows j of 3 values."""
    flat = " ".join(str(v) for row in mu for v in row)
    zeros = " ".join("0" for _ in range(12))
    return f"""<?xml version="1.0"?>
<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian">
  <ImageData WholeExtent="0 3 0 4 0 1" Origin="0 0 0" Spacing="0.01 0.01 0.002">
    <Piece Extent="0 3 0 4 0 1">
      <CellData Scalars="p" Vectors="u">
        <DataArray type="Float64" Name="alpha" format="ascii">{zeros}</DataArray>
        <DataArray type="Float64" Name="mu" format="ascii">{flat}</DataArray>
      </CellData>
    </Piece>
  </ImageData>
</VTKFile>
"""


PVD = """<?xml version="1.0"?>
<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
  <Collection>
    <DataSet timestep="0.001" group="" part="0" file="fluid_100.vti"/>
    <DataSet timestep="0.0021" group="" part="0" file="fluid_210.vti"/>
  </Collection>
</VTKFile>
"""


def write(tmp, name, text):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    return path


TIMINGS = """Loop time of 2.5 on 2 procs for 1000 steps with 500 atoms

80.0% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 1.0        | 1.2        | 1.4        |   0.0 | 48.00
Modify  | 0.5        | 0.6        | 0.7        |   0.0 | 24.00
Other   |            | 0.1        |            |       |  4.00

Neighbor list builds = 12
Loop time of 4 on 1 procs for 200 steps with 500 atoms

50.0% CPU use with 1 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg|  %CPU | %total
-----------------------------------------------------------------------
Pair    | 3          | 3          | 3          |   0.0 |  40.0 | 75.00
Other   |            | 1          |            |       |       | 25.00
"""


class Fractures(unittest.TestCase):
    """fracture.fractures on a synthetic broken zone with known branches: mouth (0.3, 0.15),
    wellbore radius 25 mm, 2 mm grains on a square packing (area d^2 per particle)."""
    XM, YM, RW, D = 0.3, 0.15, 0.025, 0.002

    def zone(self):
        xm, ym, rw, d = self.XM, self.YM, self.RW, self.D
        # a ring of broken grains at the wellbore wall (inside the near-wellbore disc)
        ring = [(xm - (rw + d) * math.sin(a), ym + (rw + d) * math.cos(a))
                for a in [k * math.pi / 16 for k in range(17)]]
        # one grain wide along -x (perpendicular to sigma3), 60 mm beyond the wall
        line = [(xm - (rw + k * d), ym) for k in range(1, 31)]
        # three grains wide towards (-1, 1)/sqrt(2), 40 mm beyond the wall
        ux, uy, nx, ny = -math.sqrt(0.5), math.sqrt(0.5), math.sqrt(0.5), math.sqrt(0.5)
        band = [(xm + (rw + k * d) * ux + s * d * nx, ym + (rw + k * d) * uy + s * d * ny)
                for k in range(1, 21) for s in (-1, 0, 1)]
        # four grains far from the wellbore, not connected to it
        lone = [(xm - 0.15 + a * d, ym - 0.1 + b * d) for a in (0, 1) for b in (0, 1)]
        return ring, line, band, lone

    def outside(self, pts):
        return [p for p in pts if math.hypot(p[0] - self.XM, p[1] - self.YM) > self.RW + 3 * self.D]

    def test_branches_their_length_direction_width_and_the_isolated_breaks(self):
        ring, line, band, lone = self.zone()
        found, isolated = fracture.fractures(ring + line + band + lone, self.XM, self.YM,
                                             self.RW, self.D, self.D ** 2)
        self.assertEqual(len(found), 2)
        self.assertEqual(isolated, 4)
        a, b = found    # longest first
        self.assertEqual(a["count"], len(self.outside(line)))
        self.assertAlmostEqual(a["length"], 0.06, delta=1e-12)
        self.assertAlmostEqual(a["angle"], 0.0, delta=1e-9)
        self.assertAlmostEqual(a["area"], a["count"] * self.D ** 2, delta=1e-15)
        self.assertAlmostEqual(a["width"], self.D, delta=1e-9)    # 27 d^2 over 60 mm - 3 d
        self.assertEqual(b["count"], len(self.outside(band)))
        self.assertAlmostEqual(b["length"], math.hypot(self.RW + 20 * self.D, self.D) - self.RW, delta=1e-12)
        self.assertAlmostEqual(b["angle"], 45.0, delta=1e-6)
        self.assertLess(abs(b["width"] / (3 * self.D) - 1), 0.1)

    def test_grains_at_the_wall_only_are_no_fracture(self):
        ring, _, _, lone = self.zone()
        self.assertEqual(fracture.fractures(ring, self.XM, self.YM, self.RW, self.D, self.D ** 2), ([], 0))
        self.assertEqual(fracture.fractures([], self.XM, self.YM, self.RW, self.D, self.D ** 2), ([], 0))
        self.assertEqual(fracture.fractures(lone, self.XM, self.YM, self.RW, self.D, self.D ** 2), ([], 4))
        # a stub of two grains just outside the disc: no fracture
        stub = [(self.XM - (self.RW + k * self.D), self.YM) for k in (4, 5)]
        self.assertEqual(fracture.fractures(ring + stub, self.XM, self.YM, self.RW, self.D, self.D ** 2), ([], 2))

    def test_a_gap_wider_than_the_link_splits_a_branch(self):
        _, line, _, _ = self.zone()
        cut = [p for p in line if not abs(p[0] - (self.XM - self.RW - 15 * self.D)) < 0.6 * self.D
               and not abs(p[0] - (self.XM - self.RW - 16 * self.D)) < 0.6 * self.D]
        found, isolated = fracture.fractures(cut, self.XM, self.YM, self.RW, self.D, self.D ** 2)
        self.assertEqual(len(found), 1)                     # the part at the wellbore
        self.assertAlmostEqual(found[0]["length"], 14 * self.D, delta=1e-12)
        self.assertEqual(isolated, 14)                      # k = 17 ... 30, cut off


class Timings(unittest.TestCase):
    def test_each_run_summary_with_and_without_timer_full(self):
        runs = run_timings(TIMINGS.splitlines())
        self.assertEqual(len(runs), 2)
        a, b = runs
        self.assertEqual((a["loop"], a["procs"], a["steps"], a["atoms"], a["cpu"]),
                         (2.5, 2, 1000, 500, 80.0))
        self.assertEqual(a["sections"], {"Pair": (1.2, None), "Modify": (0.6, None),
                                         "Other": (0.1, None)})
        self.assertEqual(a["builds"], 12)
        self.assertAlmostEqual(a["loop_cpu"], 2.0, places=12)
        self.assertEqual(b["sections"]["Pair"], (3.0, 40.0))      # timer full: its %CPU
        self.assertEqual(b["sections"]["Other"], (1.0, None))
        self.assertIsNone(b["builds"])
        self.assertAlmostEqual(b["loop_cpu"], 2.0, places=12)


class Formulas(unittest.TestCase):
    def test_pi_groups(self):
        Q = groups.flow_rate(1e-4, 0.05, 0.002)
        self.assertAlmostEqual(Q, 1e-8, delta=1e-22)
        self.assertAlmostEqual(groups.pi_group(5000, 10, 0.5, 1e-8, Q), 5.0, places=12)
        self.assertAlmostEqual(groups.pi_group(1000, 10, 0.5, 1e-8, Q), 1.0, places=12)

    def test_pi_group_newtonian_is_linear_in_k_to_three_halves_over_Q(self):
        # n = 1: Pi = (P/K) k^(3/2)/Q = (3000/3) (8e-12/1e-8) = 0.8
        self.assertAlmostEqual(groups.pi_group(3000, 3, 1.0, 4e-8, 1e-8), 0.8, places=12)

    def test_viscosity_and_tau2(self):
        self.assertAlmostEqual(groups.powerlaw_viscosity(10, 0.5, 4.0), 5.0, places=14)
        self.assertAlmostEqual(groups.powerlaw_viscosity(3, 1.0, 123.0), 3.0, places=14)
        self.assertAlmostEqual(groups.tau2(5.0, 0.6, 1e-4, 0.05, 1e6), 6e-9, delta=1e-22)

    def test_darcy(self):
        self.assertAlmostEqual(permeability.darcy_permeability(6e-7, 1e-3, 0.5, 6e-4, 25), 2e-8,
                               delta=1e-22)

    def test_paper_criterion_on_both_sides_of_each_threshold(self):
        # fracture initiation above 1/Pi1 = 0.06 and tau2 = 2e-7 (both)
        for inv_pi1, tau2, expected in ((0.2, 3e-7, True), (0.061, 2.01e-7, True),
                                        (0.03, 3e-7, False), (0.059, 1e-6, False),
                                        (0.2, 1e-7, False), (1.0, 1.99e-7, False),
                                        (0.03, 1e-7, False)):
            self.assertEqual(groups.paper_criterion(inv_pi1, tau2), expected, (inv_pi1, tau2))

    def test_peak_needs_the_pressure_to_fall_after_it(self):
        t = [0.0, 1.0, 2.0, 3.0, 4.0]
        # still rising at the end: no peak within the run, the maximum a lower bound
        r = groups.peak_analysis([100.0, 200.0, 300.0, 400.0, 500.0], t)
        self.assertEqual((r["value"], r["time"], r["confirmed"], r["startup"]), (500.0, 4.0, False, None))
        # fallen 4 % below the maximum only: not yet past (the threshold is 5 %)
        r = groups.peak_analysis([100.0, 300.0, 500.0, 490.0, 480.0], t)
        self.assertFalse(r["confirmed"])
        # 5 % below it at t = 4: past, confirmed at that row
        r = groups.peak_analysis([100.0, 300.0, 500.0, 490.0, 475.0], t)
        self.assertEqual((r["value"], r["time"], r["confirmed"], r["t_confirmed"]), (500.0, 2.0, True, 4.0))

    def test_first_fracture_peak_of_a_breakdown_then_a_higher_rise(self):
        t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
        # a rise to 1000, a fall to 900 (10 %) with bonds broken by then, a rise to 1200 at the end
        p = [200.0, 600.0, 1000.0, 960.0, 900.0, 1000.0, 1100.0, 1200.0]
        b = [0.0, 0.0, 0.0, 2.0, 5.0, 6.0, 6.0, 7.0]
        self.assertEqual(groups.first_fracture_peak(p, t, b),
                         {"value": 1000.0, "time": 2.0, "t_confirmed": 4.0})
        self.assertFalse(groups.peak_analysis(p, t)["confirmed"])     # the maximum is at the end
        # the same fall with every bond intact until t = 5: passed over (the bed's response), the
        # running maximum kept; the first fall with bonds broken is at t = 5 from 1000 Pa
        p2 = [200.0, 600.0, 1000.0, 900.0, 900.0, 940.0, 1100.0, 1200.0]
        b2 = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0]
        self.assertEqual(groups.first_fracture_peak(p2, t, b2),
                         {"value": 1000.0, "time": 2.0, "t_confirmed": 5.0})
        # bonds counted from the first row (broken before the injection do not count)
        b3 = [4.0, 4.0, 4.0, 4.0, 4.0, 4.0, 4.0, 4.0]
        self.assertIsNone(groups.first_fracture_peak(p2, t, b3))
        self.assertEqual(groups.first_fracture_peak(p2, t)["t_confirmed"], 3.0)   # no bond counts
        # only 4 % below: no fall yet
        self.assertIsNone(groups.first_fracture_peak([100.0, 1000.0, 960.0, 1100.0], t[:4]))
        # the start-up spike is not a peak either
        self.assertEqual(groups.first_fracture_peak([5000.0, 300.0, 800.0, 700.0], t[:4])["value"], 800.0)

    def test_startup_spike_is_not_the_peak(self):
        # 5000 Pa at the first fluid step, falling to 300 Pa, then the real rise to 2000 Pa
        # and a fall to 1500 Pa: the peak is 2000 Pa at t = 5, the spike is reported apart.
        p = [5000.0, 1000.0, 300.0, 800.0, 1500.0, 2000.0, 1500.0]
        t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        r = groups.peak_analysis(p, t)
        self.assertEqual((r["value"], r["time"], r["confirmed"], r["t_confirmed"]), (2000.0, 5.0, True, 6.0))
        self.assertEqual(r["startup"], (5000.0, 0.0))
        self.assertEqual(groups.startup_rows(p), [0, 1])
        # a run that only falls from its spike has no peak within it
        r = groups.peak_analysis([5000.0, 1000.0, 300.0], [0.0, 1.0, 2.0])
        self.assertEqual((r["value"], r["confirmed"], r["startup"]), (300.0, False, (5000.0, 0.0)))

    def test_regime_is_the_runs_bonds(self):
        self.assertEqual(groups.run_regime(3), "fracture")
        self.assertEqual(groups.run_regime(0), "no fracture")
        self.assertIsNone(groups.run_regime(None))
        self.assertEqual(plot_map.point_fill({"regime": "fracture"}), "C0")
        self.assertEqual(plot_map.point_fill({"regime": "no fracture"}), "none")

    def test_bad_values_raise(self):
        with self.assertRaises(ValueError):
            groups.pi_group(1000, 10, 0.5, -1e-8, 1e-8)
        with self.assertRaises(ValueError):
            permeability.darcy_permeability(6e-7, 1e-3, 0.5, 6e-4, 0.0)


class Logs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_injection_log(self):
        log = SceneLog(write(self.tmp.name, "log.inj", INJECTION_LOG))
        r = groups.analyse(log, k=1e-8)     # the permeability measured on the sample
        self.assertEqual(r["P_peak"], 5000.0)
        self.assertAlmostEqual(r["t_peak"], 0.002, places=15)   # time since t0
        self.assertAlmostEqual(r["ratio"], 5.0, places=12)
        self.assertAlmostEqual(r["Pi1"], 5.0, places=12)
        self.assertAlmostEqual(r["Pi2"], 1.0, places=12)
        self.assertAlmostEqual(r["inv_Pi1"], 0.2, places=12)
        self.assertAlmostEqual(r["mu"], 5.0, places=12)          # at the peak row, gdot = 4
        self.assertAlmostEqual(r["tau2"], 6e-9, delta=1e-22)
        self.assertFalse(r["paper_criterion_fracture"])          # tau2 below 2e-7
        self.assertEqual(r["bonds_broken"], 50.0)                # 50 - 0 since the start
        self.assertEqual(r["regime"], "fracture")               # from the run, not the criterion
        self.assertTrue(r["peak_confirmed"])                     # 4000 Pa is 20 % below it
        self.assertAlmostEqual(r["t_confirmed"], 0.003, places=15)
        self.assertIsNone(r["startup"])                          # the pressure starts rising
        self.assertAlmostEqual(r["t_first_break"], 0.002, places=15)   # 10 broken at that row
        self.assertEqual(log.params["fluid"], "guar")

    def test_groups_need_the_measured_permeability(self):
        # The paper's Table 2 k (2.23e-8 m^2 at E 1 MPa, sigma3 1000 Pa) is printed for
        # comparison and never used for Pi1 or Pi2, nor is the log's old-style 'k' parameter
        # (the scene's default before it asked for a measured one): without a measured k the
        # groups are not given. Measured 4e-8 (here, or from the scene's k_measured):
        # (4e-8)^1.5/1e-8 = 8e-4, sqrt = 0.028284271247461905, Pi1 = 500 x that.
        log = SceneLog(write(self.tmp.name, "log.inj", INJECTION_LOG))
        r = groups.analyse(log)
        self.assertTrue(r["peak_confirmed"])
        for key in ("Pi1", "Pi2", "inv_Pi1", "paper_criterion_fracture", "k"):
            self.assertIsNone(r[key], key)
        self.assertEqual(r["k_scene"], 2.23e-8)
        self.assertAlmostEqual(r["ratio"], 5.0, places=12)       # P_peak/sigma3 needs no k
        self.assertAlmostEqual(r["tau2"], 6e-9, delta=1e-22)     # nor does tau2 (mu from gdot)
        text = groups.report(r)
        self.assertIn("k: not measured on this sample, the paper's Table 2 k = 2.23e-08 m^2 for "
                      "comparison", text)
        self.assertIn("Pi1, 1/Pi1, Pi2: - (they need k measured on this sample", text)
        self.assertIn("- (no 1/Pi1 without a measured k)", text)
        self.assertNotIn("groups: Pi1 = ", text)
        r = groups.analyse(log, k=4e-8)
        self.assertAlmostEqual(r["Pi1"], 500 * 0.028284271247461905, places=10)
        self.assertIn("k = 4e-08 m^2 (measured on the sample)", groups.report(r))
        measured = INJECTION_LOG.replace("cfddem: param phi_i 0.6",
                                         "cfddem: param k_measured 4e-8\ncfddem: param phi_i 0.6")
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.km", measured)))
        self.assertAlmostEqual(r["Pi1"], 500 * 0.028284271247461905, places=10)

    def test_first_fracture_peak_reported_beside_a_later_higher_peak(self):
        # INJECTION_LOG's 5000 Pa peak, preceded by a breakdown at 3000 Pa (t = 0.002) that
        # fell to 2500 Pa (t = 0.003) with 10 bonds broken, then a rise to 5000 and a fall.
        text = INJECTION_LOG.replace(
            "     300        0.003         5000            4          490           10\n",
            "     300        0.003         2500            4          490           10\n"
            "     350        0.0035        5000            4          480           20\n")
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.bd", text)), k=1e-8)
        self.assertEqual((r["P_peak"], r["peak_confirmed"]), (5000.0, True))
        self.assertEqual(r["first_peak"]["value"], 3000.0)
        self.assertAlmostEqual(r["first_peak"]["time"], 0.001, places=12)
        self.assertIn("first fracture peak (breakdown) 3000 Pa at t = 0.001 s", groups.report(r))
        # without the breakdown the first fracture peak is the peak: not reported apart
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.inj", INJECTION_LOG)), k=1e-8)
        self.assertIsNone(r["first_peak"])
        self.assertNotIn("first fracture peak", groups.report(r))

    def test_continued_run_replaces_the_rows_after_its_restart(self):
        # The first run was killed in its block at step 130 (no Loop line); its continuation
        # read the restart file of step 120, its clock started again (Time 0.5 there), and it
        # reran 120 and 130. Merged: steps 100..150 once each, the continuation's values from
        # 120 on, times (Step - step0) dt continuous whatever the Time column says.
        first = ("cfddem: param dt 1e-3 step0 100 t0 0\n"
                 "Step Time v_p_inlet\n  100 0.0 1\n  110 0.01 2\n  120 0.02 3\n  130 0.03 99\n")
        cont = ("cfddem: param resumed_at 0.02 from x t0 0.48 step0 100 dt 1e-3\n"
                "Step Time v_p_inlet\n  120 0.5 3\n  130 0.51 4\n  140 0.52 5\n  150 0.53 4\n"
                "Loop time of 1 on 1 procs for 30 steps with 10 atoms\n")
        log = SceneLog(write(self.tmp.name, "log.a", first), write(self.tmp.name, "log.b", cont))
        self.assertEqual(log.column("Step"), [100, 110, 120, 130, 140, 150])
        self.assertEqual(log.column("v_p_inlet"), [1, 2, 3, 4, 5, 4])
        for t, expected in zip(log.time(), [0.0, 0.01, 0.02, 0.03, 0.04, 0.05]):
            self.assertAlmostEqual(t, expected, places=14)
        # the first log alone keeps its cut-off block
        self.assertEqual(SceneLog(os.path.join(self.tmp.name, "log.a")).column("v_p_inlet"), [1, 2, 3, 99])

    def test_regime_follows_the_run_on_either_side_of_the_criterion(self):
        # Above both thresholds (1/Pi1 = 0.2, tau2 = 6e-4 with E = 1e1 Pa) without a bond
        # broken by the injection: the run says no fracture. Below them with bonds broken by
        # the injection: fracture. Bonds broken before the injection (30, while the wellbore
        # opened) count for neither.
        above = INJECTION_LOG.replace("E 1e6", "E 1e1").replace(
            "500            0\n", "470           30\n").replace(
            "490           10", "470           30").replace("450           50", "470           30")
        above = above.replace("cfddem: param phi_i 0.6", "cfddem: param bonds_broken_opening 30 phi_i 0.6")
        # The pressure falls 20 % after its maximum but no bond broke: no fracture peak (the
        # bed's response to the fluid's start), so no 1/Pi1 and no criterion side either.
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.above", above)), k=1e-8)
        self.assertAlmostEqual(r["tau2"], 6e-4, delta=1e-15)
        self.assertFalse(r["peak_confirmed"])
        self.assertTrue(r["peak_without_breakage"])
        self.assertIsNone(r["inv_Pi1"])
        self.assertIsNone(r["paper_criterion_fracture"])
        self.assertEqual(r["P_max"], 5000.0)
        self.assertEqual(r["bonds_broken"], 0.0)
        self.assertEqual(r["bonds_broken_opening"], 30.0)
        self.assertEqual(r["regime"], "no fracture")
        text = groups.report(r)
        self.assertIn("no fracture peak within the run", text)
        self.assertIn("regime (from the run): no fracture", text)
        self.assertIn("broken by the injection 0, broken before it while the wellbore opened 30",
                      text)
        self.assertIn("for comparison only: - (no 1/Pi1 without a peak)", text)
        # bonds that break only after the fall do not make it a fracture peak
        later = above.replace("Loop time of 1.0 on 1 procs for 300 steps",
                              "     500        0.005         4500            1          460           40\n"
                              "Loop time of 1.0 on 1 procs for 400 steps")
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.later", later)))
        self.assertEqual(r["bonds_broken"], 10.0)
        self.assertFalse(r["peak_confirmed"])
        self.assertTrue(r["peak_without_breakage"])
        # the same run without bond counts in the log: the fall alone confirms the peak
        no_bonds = "\n".join(line.rsplit(None, 2)[0] if len(line.split()) == 6
                             and line.split()[0].isdigit() else line
                             for line in above.splitlines()) + "\n"
        no_bonds = no_bonds.replace(" v_bonds_intact v_bonds_broken", "")
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.nob", no_bonds)), k=1e-8)
        self.assertTrue(r["peak_confirmed"])
        self.assertTrue(r["paper_criterion_fracture"])
        self.assertIsNone(r["regime"])

        r = groups.analyse(SceneLog(write(self.tmp.name, "log.below", INJECTION_LOG)), k=1e-8)
        self.assertFalse(r["paper_criterion_fracture"])
        self.assertEqual(r["regime"], "fracture")
        self.assertIn("regime (from the run): fracture, 50 bonds broken by the injection",
                      groups.report(r))

    def test_no_peak_within_the_run_gives_no_peak_based_groups(self):
        # the last row rises to 6000 Pa: the maximum is at the end, a lower bound only
        rising = INJECTION_LOG.replace("     400        0.004         4000 ",
                                       "     400        0.004         6000 ")
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.rise", rising)), k=1e-8)
        self.assertFalse(r["peak_confirmed"])
        self.assertEqual((r["P_peak"], r["P_max"]), (6000.0, 6000.0))
        for key in ("ratio", "Pi1", "inv_Pi1", "paper_criterion_fracture"):
            self.assertIsNone(r[key], key)
        self.assertAlmostEqual(r["Pi2"], 1.0, places=12)        # sigma3-based: still given
        text = groups.report(r)
        self.assertIn("no peak within the run", text)
        self.assertIn("Pi1: -  1/Pi1: - (no peak)  Pi2 = 1", text)
        self.assertNotIn("P_peak/sigma3 =", text)

    def test_k_and_mu_overrides(self):
        log = SceneLog(write(self.tmp.name, "log.inj", INJECTION_LOG))
        r = groups.analyse(log, k=4e-8, mu=2.0)
        # (4e-8)^1.5 = 8e-12, /1e-8 = 8e-4, sqrt = 0.028284271247461905
        self.assertAlmostEqual(r["Pi1"], 500 * 0.028284271247461905, places=10)
        self.assertAlmostEqual(r["tau2"], 2.4e-9, delta=1e-22)

    def test_inlet_viscosity_from_the_snapshot_nearest_the_peak(self):
        # Patch y in [0.01, 0.03] on xhi holds the cells (i = 2, j = 1) and (2, 2): at the
        # snapshot nearest the peak (t = 0.0021 s vs t_peak = 0.002 s) mu = 6 and 4, mean 5.
        write(self.tmp.name, "fluid.pvd", PVD)
        write(self.tmp.name, "fluid_100.vti", vti([[100] * 3] * 4))
        write(self.tmp.name, "fluid_210.vti", vti([[1, 1, 1], [9, 9, 6], [9, 9, 4], [1, 1, 1]]))
        text = INJECTION_LOG.replace("v_gdot_inlet", "v_other").replace(
            "cfddem: param phi_i 0.6", "cfddem: param vtk ./fluid.pvd y_in_lo 0.01 y_in_hi 0.03 phi_i 0.6")
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.inj", text)))
        self.assertAlmostEqual(r["mu"], 5.0, places=12)
        self.assertIn("fluid_210.vti", r["mu_source"])
        self.assertAlmostEqual(r["tau2"], 6e-9, delta=1e-22)

    def test_inlet_viscosity_estimate_without_fluid_data(self):
        # Christopher-Middleman shear rate 0.78 U/sqrt(k (1 - phi_i)) = 0.78e-4/sqrt(0.4e-8)
        # = 1.2333 1/s; mu = 10 * 1.2333^-0.5 = 9.0045 Pa s.
        text = INJECTION_LOG.replace("v_gdot_inlet", "v_other")
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.inj", text)), k=1e-8)
        self.assertAlmostEqual(r["mu"], 10 * (0.78e-4 / (0.4e-8) ** 0.5) ** -0.5, places=10)
        self.assertIn("estimate", r["mu_source"])
        # without a measured k the estimate takes Table 2's (2.23e-8 m^2) and says so
        r = groups.analyse(SceneLog(write(self.tmp.name, "log.inj", text)))
        self.assertAlmostEqual(r["mu"], 10 * (0.78e-4 / (2.23e-8 * 0.4) ** 0.5) ** -0.5, places=10)
        self.assertIn("with the paper's Table 2 k", r["mu_source"])

    def test_permeability_log(self):
        r = permeability.analyse(SceneLog(write(self.tmp.name, "log.perm", PERM_LOG)))
        self.assertAlmostEqual(r["k"], 2e-8, delta=1e-22)
        self.assertEqual(r["q_source"], "v_q_inlet")
        self.assertTrue(r["steady"])
        self.assertEqual(r["paper_k"], 2.23e-8)                 # Table 2, E 1 MPa, sigma3 1000 Pa

    def test_permeability_without_flow_column_uses_U_A(self):
        text = "\n".join(line.rsplit(None, 1)[0] if line[:1] in (" ", "S") else line
                         for line in PERM_LOG.splitlines())
        r = permeability.analyse(SceneLog(write(self.tmp.name, "log.perm", text)))
        self.assertEqual(r["q_source"], "U A")
        self.assertAlmostEqual(r["k"], 2e-8, delta=1e-22)

    def test_unsteady_run_is_flagged(self):
        text = PERM_LOG.replace("24.999", "20.0")
        r = permeability.analyse(SceneLog(write(self.tmp.name, "log.perm", text)))
        self.assertFalse(r["steady"])

    def test_result_lines_read_by_word(self):
        text = INJECTION_LOG + (
            'print "cfddem: result P_peak $(v_P_peak) Pa"\n'
            "cfddem: result P_peak 4000 Pa P_peak/sigma3 4\n"
            "cfddem: result P_peak 5000 Pa P_peak/sigma3 5 (mu 1.2 Pa s at gdot 3 1/s)\n"
            "cfddem: result bonds intact 450 of 500, broken by the injection 50\n")
        log = SceneLog(write(self.tmp.name, "log.res", text))
        self.assertEqual(len(log.results), 3)
        self.assertEqual(log.result("P_peak"), 5000.0)    # the last line that has it
        self.assertEqual(log.result("P_peak/sigma3"), 5.0)
        self.assertEqual(log.result("gdot"), 3.0)
        self.assertEqual(log.result("intact"), 450.0)
        self.assertEqual(log.result("injection"), 50.0)
        with self.assertRaises(LogError) as cm:
            log.result("Pa")    # a word, but never followed by a number
        self.assertIn("no 'cfddem: result ... Pa VALUE' line", str(cm.exception))

    def test_missing_column_names_it(self):
        path = write(self.tmp.name, "log.bad", INJECTION_LOG.replace("v_p_inlet", "v_other"))
        with self.assertRaises(LogError) as cm:
            groups.analyse(SceneLog(path))
        self.assertIn("v_p_inlet", str(cm.exception))
        proc = subprocess.run([sys.executable, os.path.join(ANALYSIS, "groups.py"), path],
                              capture_output=True, text=True)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("no thermo column v_p_inlet", proc.stderr)

    def test_command_line_and_plots(self):
        inj = write(self.tmp.name, "log.inj", INJECTION_LOG)
        perm = write(self.tmp.name, "log.perm", PERM_LOG)
        proc = subprocess.run([sys.executable, os.path.join(ANALYSIS, "groups.py"), inj,
                               "--perm-log", perm], capture_output=True, text=True)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        # k = 2e-8 from the permeability log: (2e-8)^1.5/1e-8 = 2.828427e-4, sqrt = 0.016818
        self.assertIn("Pi1 = 8.40896", proc.stdout)
        for tool, extra in (("plot_pressure.py", []), ("plot_map.py", ["--k", "1e-8"])):
            png = os.path.join(self.tmp.name, tool + ".png")
            proc = subprocess.run([sys.executable, os.path.join(ANALYSIS, tool), "-o", png, inj]
                                  + extra, capture_output=True, text=True)
            self.assertEqual(proc.returncode, 0, proc.stderr)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

        # --paper-time: a similar scene's time to the paper-scale case's, 1/s^(1 + 1/n)
        scaled = INJECTION_LOG.replace("cfddem: param K 10 n 0.5 fluid guar",
                                       "cfddem: param K 10 n 0.5 fluid guar scale 0.25")
        log = SceneLog(write(self.tmp.name, "log.scaled", scaled))
        self.assertAlmostEqual(plot_pressure.paper_time_factor(log), 0.25 ** -3.0, places=9)
        png = os.path.join(self.tmp.name, "paper_time.png")
        proc = subprocess.run([sys.executable, os.path.join(ANALYSIS, "plot_pressure.py"), "-o",
                               png, os.path.join(self.tmp.name, "log.scaled"), "--paper-time"],
                              capture_output=True, text=True)
        self.assertEqual(proc.returncode, 0, proc.stderr)


if __name__ == "__main__":
    unittest.main()
