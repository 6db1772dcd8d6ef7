#!/usr/bin/python3
"""Scene tests: the reduced injection scene (guar) and the permeability scene run to the
end with finite, bounded state, and the analysis tools read their logs. Physics asserted
on every thermo row: the outlet flow equals the inlet flow (no particle leaves the box,
so the fluid volume is conserved); broken bonds never decrease and intact + broken stays
constant (no bond forms or heals during the injection, every bond lost is counted
broken); the permeability matches the Di Felice closed form; the injection pressure lies
in the band a finer fluid grid of the same scene gives.

Usage: test_scenes.py LMP_CFDDEM [injection|permeability ...] [unittest options]
Reduced sizes (scale 0.15, about 1000 particles, 15 x 7 fluid cells); each well under
a minute on 2 cores.
"""
import math
import re
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, ROOT)  # the repository root: the `tools` package
from tools.analysis import groups  # noqa: E402
from tools.analysis import permeability  # noqa: E402
from tools.analysis.scene_log import SceneLog  # noqa: E402

LMP = None


def run(scene, tmp, extra, log_name="log.lammps"):
    inputdir = os.path.join(ROOT, "inputs", scene)
    cmd = [LMP, "-in", os.path.join(inputdir, "in." + scene), "-var", "inputdir", inputdir,
           "-var", "out", tmp, "-log", os.path.join(tmp, log_name)] + extra
    proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=600)
    if proc.returncode:
        raise AssertionError(f"{scene}: lmp_cfddem exit status {proc.returncode}:\n"
                             + "\n".join((proc.stdout + proc.stderr).splitlines()[-15:]))
    return SceneLog(os.path.join(tmp, log_name))


def fluid_rows(log, cols):
    """Keep the rows with fluid columns (earlier thermo blocks, compaction, lack them)."""
    rows = [i for i, t in enumerate(log.columns["v_q_inlet"]) if not math.isnan(t)]
    # Step too: the log's times are counted in steps from the injection's start
    for c in list(cols) + [c for c in ("Step", "Time") if c in log.columns and c not in cols]:
        log.columns[c] = [log.columns[c][i] for i in rows]
    return len(rows)


def worst_flow_imbalance(log):
    """Largest |outlet - inlet flow| over the rows, relative to the largest inlet flow."""
    qi, qo = log.columns["v_q_inlet"], log.columns["v_q_outlet"]
    return max(abs(b - a) for a, b in zip(qi, qo)) / max(abs(a) for a in qi)


def all_finite(log, names):
    return all(math.isfinite(v) for name in names for v in log.columns.get(name, [float("nan")]))


U, SCALE, SIGMA3 = 3e-3, 0.15, 1000.0
COLS = ["v_p_inlet", "v_q_inlet", "v_q_outlet", "v_mu_max", "v_alpha_min", "v_bonds_intact",
        "v_bonds_broken"]
# The same bonded sample injected on a finer fluid grid (cells 4.5 mm instead of 6 mm) for
# 0.1 s. The inlet pressure is not grid-converged at this size (the wellbore mouth spans
# about one cell, and the pressure near a line source grows as the cells shrink); measured
# here, from t = 0.03 s on the 6 mm run gives 0.974..1.003 of the 4.5 mm run (2026-12-18, the
# sample loaded with sigma1 after bonding; 0.967..0.977 from the unbonded packing loaded with
# sigma1, 0.85..0.88 with the earlier viscoelastic damping; and a 9 mm run 0.73..0.83). The two
# runs' grains move apart once their fluids differ, so the ratio carries a per cent or so of
# that besides the grid's effect. The band [0.75, 1.02] holds it with margin and fails when
# either run's pressure changes by a factor the grid cannot explain.
BAND = (0.75, 1.02)




class Injection(unittest.TestCase):
    """The reduced injection scene (guar, U 3e-3 m/s, 0.2 s) and the same bonded sample on a
    finer fluid grid for 0.1 s."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        tmp = cls.tmp.name
        extra = ["-var", "U", str(U), "-var", "scale", str(SCALE), "-var", "fluid", "guar"]
        cls.log = run("injection", tmp, extra + ["-var", "n_compact", "8000",
                                                 "-var", "t_inject", "0.2"])
        with open(cls.log.path, errors="replace") as f:
            cls.text = f.read()
        cls.has_columns = all(c in cls.log.columns for c in COLS)
        if cls.has_columns:
            cls.nrows = fluid_rows(cls.log, COLS + ["Time"])
            # the groups' arithmetic on a real log (k: the scene's sample is not measured
            # here; Table 2's value stands in for the one the permeability scene would give)
            cls.r = groups.analyse(cls.log, k=2.23e-8)
            print(groups.report(cls.r))
        cls.files = {f: os.path.exists(os.path.join(tmp, f)) for f in ("bonded.restart", "fluid.pvd")}
        cls.fine = None
        if cls.files["bonded.restart"]:
            cls.fine = run("injection", tmp, ["-var", "stage", "inject", "-var", "sample",
                                              os.path.join(tmp, "bonded.restart"),
                                              "-var", "t_inject", "0.1", "-var", "cell", "0.0045"]
                           + extra, log_name="log.fine")
            fluid_rows(cls.fine, ["v_q_inlet", "v_q_outlet", "v_p_inlet", "Time"])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertTrue(self.has_columns, "thermo has the fluid and bond columns")

    def test_sample_at_rest_before_bonding_and_after_opening(self):
        # a bed whose servo walls still move pumps fluid in or out of the cell (in.rest)
        for stage in ("settle", "relax"):
            self.assertIn(f"cfddem: rest {stage} after", self.text)
            self.assertNotIn(f"WARNING: {stage}: not at rest", self.text)
        # the kinetic energy limit: 2.5e-6 of the elastic energy sigma3^2 V / E of a 2 mm grain
        # (in.prepare's default, scale-free), and the energy and speed reached below the limits
        limit = 2.5e-6 * SIGMA3 ** 2 * (math.pi * 0.002 ** 3 / 6) / 1e6
        rows = re.findall(r"cfddem: rest \w+ after \d+ steps: wall speed (\S+) m/s \(limit (\S+)\), "
                          r"kinetic energy (\S+) J per particle \(limit (\S+)\)", self.text)
        self.assertEqual(len(rows), 2, "one rest line per stage")
        for v, v_limit, ke, ke_limit in rows:
            self.assertAlmostEqual(float(ke_limit) / limit, 1.0, delta=1e-9)
            self.assertLess(float(ke), float(ke_limit))
            self.assertLess(float(v), float(v_limit))
            self.assertEqual(float(v_limit), 1e-5)

    def test_rows_finite_and_bounded(self):
        self.assertGreater(self.nrows, 10)
        self.assertTrue(all_finite(self.log, COLS))
        p = self.log.columns["v_p_inlet"]
        self.assertLess(max(abs(v) for v in p), 1e3 * SIGMA3)
        alpha = self.log.columns["v_alpha_min"]
        self.assertTrue(all(0 < a <= 1 for a in alpha), "void fraction in (0, 1]")

    def test_inlet_flow_is_U_l_b_and_the_outlets_take_it_all(self):
        Q = U * 0.05 * SCALE * 0.002
        self.assertTrue(all(abs(v - Q) <= 1e-6 * Q for v in self.log.columns["v_q_inlet"][1:]))
        # no particle leaves the box: the fluid volume is conserved (8 printed digits)
        self.assertLessEqual(worst_flow_imbalance(self.log), 1e-6)

    def test_inlet_pressure_positive(self):
        # fluid pushed into a bed with p = 0 outlets: sign flips mean the coupling oscillates
        p = self.log.columns["v_p_inlet"]
        negative = sum(1 for v in p[1:] if v < 0) / max(1, len(p) - 1)
        self.assertLessEqual(negative, 0.05, f"{100 * negative:.0f} % of the rows negative")

    def test_bonds_never_form_heal_or_go_uncounted(self):
        intact, broken = self.log.columns["v_bonds_intact"], self.log.columns["v_bonds_broken"]
        total = [a + b for a, b in zip(intact, broken)]
        self.assertGreater(total[0], 0)
        self.assertTrue(all(t == total[0] for t in total), "intact + broken constant")
        self.assertTrue(all(b >= a for a, b in zip(broken, broken[1:])), "broken never decreases")
        # counted from the injection's start; those broken while the wellbore opened apart
        self.assertEqual(broken[0], 0)
        self.assertEqual(total[0], self.log.param("bonds_at_start"))

    def test_groups_finite_and_pi1_only_with_a_peak(self):
        r = self.r
        for key in ("P_peak", "Pi2", "tau2"):
            self.assertTrue(math.isfinite(r[key]) and r[key] > 0, key)
        self.assertEqual(r["Pi1"] is not None, r["peak_confirmed"])
        if r["Pi1"] is not None:
            self.assertTrue(math.isfinite(r["Pi1"]) and r["Pi1"] > 0)

    def test_outputs_written(self):
        self.assertTrue(self.files["bonded.restart"], "bonded sample restart")
        self.assertTrue(self.files["fluid.pvd"], "fluid VTK series index")

    def test_finer_grid_pressure_in_band(self):
        self.assertIsNotNone(self.fine)
        self.assertLessEqual(worst_flow_imbalance(self.fine), 1e-6)
        coarse = dict(zip((round(t, 6) for t in self.log.time()), self.log.columns["v_p_inlet"]))
        ratios = [coarse[round(t, 6)] / p for t, p in zip(self.fine.time(),
                                                          self.fine.columns["v_p_inlet"])
                  if t >= 0.03 and round(t, 6) in coarse]
        self.assertGreater(len(ratios), 20)
        self.assertTrue(all(BAND[0] <= x <= BAND[1] for x in ratios),
                        f"p_inlet (6 mm) / p_inlet (4.5 mm) from t = 0.03 s: "
                        f"{min(ratios):.3f}..{max(ratios):.3f}, band {BAND}")


def difelice_permeability(alpha, d=0.002, mu=1e-3, rho=1000.0, U=1e-3):
    """k of a uniform frozen bed in model A with Di Felice drag (doc fix_cfd_coupling):
    alpha dp/dx = n_p beta u, u = U/alpha, n_p = (1 - alpha)/V_p, so k = mu alpha^2/(n_p beta)
    with beta = 0.5 C_d rho (pi d^2/4) |u| alpha^(2 - chi), Re = rho d alpha |u|/mu."""
    u = U / alpha
    re = rho * d * alpha * u / mu
    cd = (0.63 + 4.8 / math.sqrt(re)) ** 2
    chi = 3.7 - 0.65 * math.exp(-0.5 * (1.5 - math.log10(re)) ** 2)
    beta = 0.5 * cd * rho * math.pi * d * d / 4 * u * alpha ** (2 - chi)
    n_p = (1 - alpha) / (math.pi * d ** 3 / 6)
    return mu * alpha ** 2 / (n_p * beta)



class Permeability(unittest.TestCase):
    """The permeability scene (water through the frozen bed, scale 0.15)."""

    @classmethod
    def setUpClass(cls):
        with tempfile.TemporaryDirectory() as tmp:
            cls.log = run("permeability", tmp,
                          ["-var", "scale", "0.15", "-var", "n_compact", "8000",
                           "-var", "n_fluid", "50"])
        cls.nrows = fluid_rows(cls.log, ["v_q_inlet", "v_q_outlet", "v_p_inlet"])
        cls.r = permeability.analyse(cls.log)
        print(permeability.report(cls.r))

    def test_flow_balance_and_steady_state(self):
        self.assertGreater(self.nrows, 5)
        self.assertLessEqual(worst_flow_imbalance(self.log), 1e-6)
        self.assertTrue(self.r["steady"], "inlet pressure steady over the last quarter")

    def test_k_against_the_di_felice_closed_form(self):
        k = self.r["k"]
        self.assertTrue(math.isfinite(k) and k > 0)
        # 2 mm spheres at 3D solid fraction about 0.55: Kozeny-Carman gives ~1e-8 m^2 and the
        # paper ~2e-8; a factor 10 either way would mean a broken set-up, not a model choice.
        self.assertTrue(1e-9 < k < 2e-7, k)
        # The bed's mean void fraction in the closed form; the mapped alpha varies from cell
        # to cell (walls, packing), which the mean does not see: 10 % allowed.
        k_cf = difelice_permeability(1.0 - self.log.param("phi"))
        self.assertLess(abs(k / k_cf - 1), 0.1, f"k / closed form = {k / k_cf:.4f}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    LMP = os.path.abspath(sys.argv.pop(1))
    names = {"injection": "Injection", "permeability": "Permeability"}
    sys.argv[1:] = [names.get(a, a) for a in sys.argv[1:]]
    unittest.main()
