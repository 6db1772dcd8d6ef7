#!/usr/bin/python3
"""tools/studies/study.py: its bookkeeping on hand-made data, and with LMP_CFDDEM given, a
two-case study end to end (both cases at once, k measured on each case's own sample, a
rerun that reuses what is finished).

Usage: test_study_tool.py [LMP_CFDDEM]
"""
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, ROOT)  # the repository root: the `tools` package
from tools.studies import study  # noqa: E402
from tools.analysis import groups  # noqa: E402
from tools.analysis import permeability  # noqa: E402
from tools.analysis.scene_log import SceneLog  # noqa: E402

LMP = None


def read(path):
    with open(path) as f:
        return f.read()


class Args:
    out, scale, accuracy, similar, t_inject = "/o", 0.25, "recommended", False, None
    lmp, np, restart_every, stop_drop, stop_hold = "lmp", 1, 20000, 0.1, 1.0
    inject_var, perm_var = [], []


class Settings(unittest.TestCase):
    def test_dem_step(self):
        # Rayleigh step of the paper's sphere (r 1 mm, 2650 kg/m^3, nu 0.3), written out here
        def rayleigh(E):
            return math.pi * 1e-3 * math.sqrt(2650 * 2 * 1.3 / E) / (0.1631 * 0.3 + 0.8766)
        self.assertAlmostEqual(study.rayleigh_step(1e6), rayleigh(1e6), delta=1e-18)
        guar = study.case("guar", 5e-4, 1000, 1e6)
        self.assertEqual(study.dem_step(guar, "recommended"), 5e-5)
        self.assertEqual(study.dem_step(guar, "paper"), 1e-5)
        stiff = study.case("newtonian", 3e-3, 1e4, 1e7)
        self.assertEqual(study.dem_step(stiff, "recommended"),
                         float(f"{0.177 * rayleigh(1e7):.2g}"))
        self.assertEqual(study.dem_step(stiff, "paper"), 1e-6)
        # xanthan keeps the paper's step whatever is asked
        self.assertEqual(study.dem_step(study.case("xanthan", 5e-4, 1000, 1e6), "recommended"),
                         1e-5)

    def test_similar_keeps_L_U_to_the_n(self):
        for fluid, n in (("guar", 0.41), ("xanthan", 0.1547), ("newtonian", 1.0)):
            c = study.case(fluid, 5e-4, 1000, 1e6)
            self.assertEqual(study.similar(c, 1.0, 90.0), (5e-4, 90.0))
            U, T = study.similar(c, 0.25, 90.0)
            self.assertAlmostEqual(0.25 * U ** n, 1.0 * 5e-4 ** n, delta=1e-12 * 5e-4 ** n)
            # the flow time L/U scales the same way as T
            self.assertAlmostEqual(T / 90.0, (0.25 / U) / (1.0 / 5e-4), delta=1e-12)

    def test_paper_scale_groups_of_a_similar_scene(self):
        # P_peak 4000 Pa, guar K 11, n 0.41, k 1e-8, phi_i 0.55 at the paper's U 5e-4, l 0.05,
        # b 0.002, sigma3 1000, E 1e6, written out here
        c = study.case("guar", 5e-4, 1000, 1e6)
        r = {"K": 11.0, "n": 0.41, "phi_i": 0.55, "P_peak": 4000.0, "peak_confirmed": True}
        g = study.paper_scale_groups(r, c, 1e-8)
        Q = 5e-4 * 0.05 * 0.002
        scale = ((1e-8) ** 1.5 / Q) ** 0.41
        self.assertAlmostEqual(g["inv_Pi1"], 1.0 / (4000.0 / 11.0 * scale), delta=1e-12)
        self.assertAlmostEqual(g["Pi2"], 1000.0 / 11.0 * scale, delta=1e-12)
        gdot = 0.78 * 5e-4 / math.sqrt(1e-8 * 0.45)
        mu = 11.0 * gdot ** (0.41 - 1.0)
        self.assertAlmostEqual(g["tau2"], mu * 0.55 * 5e-4 / (0.05 * 1e6), delta=1e-20)
        r["peak_confirmed"] = False
        self.assertIsNone(study.paper_scale_groups(r, c, 1e-8)["inv_Pi1"])

    def test_injection_job_carries_the_case(self):
        args = Args()
        c = study.case("guar", 1.4e-3, 1000, 1e6)
        folder, cmd, t_end = study.injection_job(args, c, 90.0)
        # the folder names the setting: a changed recommendation never reuses old cases
        self.assertEqual(folder, "/o/scale_0.25_dtR0.177_every10/guar_U0.0014_s1000_E1e6")
        self.assertEqual(t_end, 90.0)
        words = " ".join(cmd)
        for piece in ("--var U 0.0014", "--var sigma3 1000", "--var E 1e+06",
                      "--inject-var dt 5e-05", "--inject-var every 10",
                      "--inject-var t_inject 90", "--inject-var stop_drop 0.1"):
            self.assertIn(piece, words)
        args.similar = True
        _, cmd, t_end = study.injection_job(args, c, 90.0)
        U = 1.4e-3 * 0.25 ** (-1 / 0.41)
        self.assertIn(f"--var U {U:.6g}", " ".join(cmd))
        self.assertAlmostEqual(t_end, 90.0 * 0.25 ** (1 + 1 / 0.41), delta=1e-9)
        # the paper's setting, and xanthan (not priced) at the paper's setting under either
        args.similar, args.accuracy = False, "paper"
        folder, cmd, _ = study.injection_job(args, c, 90.0)
        self.assertEqual(folder, "/o/scale_0.25_paper/guar_U0.0014_s1000_E1e6")
        self.assertIn("--inject-var dt 1e-05 --inject-var every 10", " ".join(cmd))
        args.accuracy = "recommended"
        folder, cmd, _ = study.injection_job(args, study.case("xanthan", 1.4e-3, 1000, 1e6), 90.0)
        self.assertIn("--inject-var dt 1e-05 --inject-var every 10", " ".join(cmd))
        # the folder names the setting the case runs at, not the one asked for
        self.assertEqual(folder, "/o/scale_0.25_paper/xanthan_U0.0014_s1000_E1e6")


class Cases(unittest.TestCase):
    def test_studies_hold_the_papers_cases(self):
        v = study.STUDIES["validation"]["cases"]
        self.assertEqual(sorted(c["sigma3"] for c in v), [500, 750, 1000, 1250, 1500])
        self.assertTrue(all(c["U"] == 5e-4 and c["E"] == 1e6 and c["fluid"] == "guar" for c in v))
        rates = {(c["fluid"], c["U"]) for c in study.STUDIES["rate"]["cases"]}
        self.assertEqual(rates, {(f, U) for f in ("guar", "xanthan") for U in (5e-4, 1.4e-3, 3e-3)})
        mod = {(c["E"], c["sigma3"]) for c in study.STUDIES["modulus"]["cases"]}
        self.assertEqual(mod, {(1e6, 1000), (1e7, 1e4), (1e9, 1e6)})
        self.assertEqual(study.STUDIES["modulus"]["T"], 45.0)
        self.assertEqual(len(study.STUDIES["fluids"]["cases"]), 6)

    def test_a_shared_case_has_one_folder_and_one_permeability_sample(self):
        args = Args()
        shared = study.case("guar", 5e-4, 1000, 1e6)
        folders = {study.injection_job(args, c, 90.0)[0] for s in ("validation", "fluids", "rate")
                   for c in study.STUDIES[s]["cases"] if c == shared}
        self.assertEqual(len(folders), 1)
        everything, _ = study.study_cases("map")
        names = [study.case_name(c) for c, _ in everything]
        self.assertEqual(len(names), len(set(names)))
        self.assertIn(study.case_name(shared), names)
        # the permeability sample depends on sigma3 and E only
        a = study.perm_folder(args, study.case("guar", 5e-4, 1000, 1e6))
        b = study.perm_folder(args, study.case("xanthan", 3e-3, 1000, 1e6))
        self.assertEqual(a, b)
        self.assertNotEqual(a, study.perm_folder(args, study.case("guar", 5e-4, 1e4, 1e7)))


LOG = """cfddem: param fluid guar K 11 n 0.41 U 1.4e-3 l 0.05 b 0.002 sigma3 1000 E 1e6
cfddem: param k 2.23e-8 phi_i 0.58 scale 1 dt 5e-05 every 10 t0 0 step0 1000
Step Time v_p_inlet v_bonds_broken
1000 0.05 0 0
1100 0.055 120.5 0
1200 0.06 130.25 3
"""


class Progress(unittest.TestCase):
    def test_progress_reads_the_last_row_and_the_injection_clock(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "log.inject.1")
            with open(path, "w") as f:
                f.write(LOG)
            t, p, broken = study.progress_of(path)
            self.assertAlmostEqual(t, 200 * 5e-5, delta=1e-15)   # (1200 - step0) dt
            self.assertEqual((p, broken), (130.25, 3))
            with open(path, "w") as f:
                f.write(LOG.split("Step")[0])
            self.assertIsNone(study.progress_of(path))

    def test_table_marks_no_peak_and_running(self):
        row = {"case": "c", "U": 1e-3, "t_end": 5.0, "P_peak": 1234.5, "confirmed": False,
               "t_peak": 5.0, "t_first_break": None, "bonds": 0, "regime": "no fracture",
               "reach": 0.0, "angle": None, "ratio": 1.2345, "k": None, "k_steady": None,
               "k_paper": 2.23e-8, "inv_Pi1": None, "Pi2": None, "tau2": 1e-7,
               "paper": "x", "finished": False}
        line = study.table_rows([row])[0]
        self.assertEqual(line[3], "1234.5 >")
        self.assertEqual(line[7], "no fracture (running)")
        self.assertEqual(line[10], "-")          # no fracture diagnostics without dumps
        self.assertEqual(line[14], "-")          # no 1/Pi1 without a measured k
        row.update(confirmed=True, finished=True)
        line = study.table_rows([row])[0]
        self.assertEqual((line[3], line[7]), ("1234.5", "no fracture"))
        row["fractures"] = [{"length": 0.0832, "angle": 4.4, "width": 0.0051}] * 4
        self.assertEqual(study.table_rows([row])[0][10],
                         "4: 83 mm at 4 deg, 5.1 mm wide; 83 mm at 4 deg, 5.1 mm wide; "
                         "83 mm at 4 deg, 5.1 mm wide; 1 more")

    def test_peaks_figure_data(self):
        def row(fluid, U_scene, U_case, s3, E, P, ok):
            return {"fluid": fluid, "U": U_scene, "U_case": U_case, "sigma3": s3, "E": E,
                    "P_peak": P, "confirmed": ok}
        rows = [row("guar", 0.05, 5e-4, 1000.0, 1e6, 3750.0, True),
                row("guar", 0.05, 5e-4, 500.0, 1e6, 2400.0, True),
                row("guar", 0.30, 3e-3, 1000.0, 1e6, 5800.0, True),
                row("xanthan", 2.0, 3e-3, 1000.0, 1e6, 2700.0, False)]
        # validation: P_peak/sigma3 against sigma3, sorted by sigma3
        self.assertEqual(study.peak_series("validation", rows[:2]),
                         {"guar": [(500.0, 4.8, True), (1000.0, 3.75, True)]})
        # rate: P_peak against the paper-scale U of the case, not the similar scene's speed
        self.assertEqual(study.peak_series("rate", rows),
                         {"guar": [(5e-4, 2400.0, True), (5e-4, 3750.0, True), (3e-3, 5800.0, True)],
                          "xanthan": [(3e-3, 2700.0, False)]})
        self.assertEqual(study.peak_series("modulus", rows[2:3]), {"guar": [(1e6, 5800.0, True)]})
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "p.png")
            study.plot_peaks(path, "rate", "t", rows)
            self.assertGreater(os.path.getsize(path), 1000)

    def test_pressure_axis_leaves_the_start_up_spike_out(self):
        rows = [{"P_peak": 2652.0}, {"P_peak": 1797.0}, {"P_peak": None}]
        # a spike of 85000 Pa above peaks of 2652 and 1797 Pa: the axis ends at 1.25 x 2652
        self.assertAlmostEqual(study.pressure_top(rows, 85000.0), 3315.0, places=9)
        # histories that stay below that: the axis is left to matplotlib
        self.assertIsNone(study.pressure_top(rows, 3000.0))
        self.assertIsNone(study.pressure_top([{"P_peak": None}], 85000.0))

    def test_groups_figure_data(self):
        # Pi1 = 1/(1/Pi1); Pi1/Pi2 = P_peak/sigma3; rows without a peak or without k left out
        rows = [{"fluid": "guar", "sigma3": 1000.0, "Pi2": 0.5, "inv_Pi1": 1.0 / 1.875},
                {"fluid": "guar", "sigma3": 500.0, "Pi2": 0.25, "inv_Pi1": 1.0 / 1.2},
                {"fluid": "guar", "sigma3": 750.0, "Pi2": 0.375, "inv_Pi1": None},
                {"fluid": "guar", "sigma3": 1250.0, "Pi2": None, "inv_Pi1": None}]
        pts = study.group_points(rows)
        self.assertEqual([(p[2], p[3]) for p in pts], [(500.0, "guar"), (1000.0, "guar")])
        self.assertAlmostEqual(pts[0][1] / pts[0][0], 4.8, places=12)     # 2400 Pa / 500 Pa
        self.assertAlmostEqual(pts[1][1] / pts[1][0], 3.75, places=12)    # 3750 Pa / 1000 Pa
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "g.png")
            study.plot_groups(path, "t", rows)
            self.assertGreater(os.path.getsize(path), 1000)


class MapOfTables(unittest.TestCase):
    """study.py map --tables: the map of the cases in study tables of several scales."""

    @staticmethod
    def row(case, P, ok, regime, mech, inv_pi1, tau2, running=False):
        return {"case": case, "U": 0.1, "t_end": 0.5, "P_peak": P, "confirmed": ok,
                "t_peak": 0.1, "t_first_break": 0.01, "bonds": 3, "regime": regime,
                "mechanism": mech, "reach": 0.01, "angle": 5.0, "ratio": P / 1000.0,
                "k": 8e-9, "k_steady": True, "k_paper": 2.23e-8, "inv_Pi1": inv_pi1,
                "Pi2": 0.5, "tau2": tau2, "paper": "p, with a comma", "finished": not running}

    def write(self, tmp, name, rows):
        stem = os.path.join(tmp, name)
        study.write_table(stem + ".md", stem + ".csv", "t", rows, "n")
        return stem + ".csv"

    def test_rows_of_two_scales_and_a_shared_case(self):
        r = self.row
        with tempfile.TemporaryDirectory() as tmp:
            a = self.write(tmp, "rate_scale0.15_similar", [
                r("guar_U0.003_s1000_E1e6", 4593.4, True, "fracture", "grain displacement", 0.4894, 4.218e-8),
                r("guar_U0.0005_s1500_E1e6", 4374.5, False, "fracture", "infiltration", None, 2e-8)])
            b = self.write(tmp, "fluids_scale0.15_similar", [     # the shared case again
                r("guar_U0.003_s1000_E1e6", 4593.4, True, "fracture", "grain displacement", 0.4894, 4.218e-8)])
            c = self.write(tmp, "modulus_scale0.5_similar", [     # same name, another scale
                r("guar_U0.003_s1000_E1e6", 2750.5, True, "fracture", None, 0.0128, 7.4e-9),
                r("xanthan_U0.003_s1e6_E1e9", 16000.0, False, "no fracture", None, None, 4e-11, True)])
            rows = study.map_rows([a, b, c])
            self.assertEqual([(x["case"], x["scale"]) for x in rows],
                             [("guar_U0.003_s1000_E1e6", 0.15), ("guar_U0.0005_s1500_E1e6", 0.15),
                              ("guar_U0.003_s1000_E1e6", 0.5), ("xanthan_U0.003_s1e6_E1e9", 0.5)])
            self.assertEqual([x["fluid"] for x in rows], ["guar", "guar", "guar", "xanthan"])
            # the mechanism and "(running)" dropped: the regime plot_map fills by
            self.assertEqual([x["regime"] for x in rows],
                             ["fracture", "fracture", "fracture", "no fracture"])
            self.assertEqual([x["confirmed"] for x in rows], [True, False, True, False])
            self.assertEqual([x["P_peak"] for x in rows], [4593.4, 4374.5, 2750.5, 16000.0])
            self.assertEqual([x["inv_Pi1"] for x in rows], [0.4894, None, 0.0128, None])
            self.assertEqual(rows[0]["tau2"], 4.218e-8)
            self.assertEqual(study.table_scale("/x/validation_scale0.15_similar.csv"), 0.15)
            self.assertEqual(study.table_scale("/x/rate_scale1e-05.csv"), 1e-5)
            self.assertEqual(study.table_scale("/x/rate_similar.csv"), 1.0)
            # the command: a table and the figure, the cases without 1/Pi1 marked off the map
            out = os.path.join(tmp, "map")
            r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "studies", "study.py"),
                                "map", "--tables", a, b, c, "--out", out],
                               capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 0, r.stderr)
            md = read(os.path.join(out, "map_tables.md"))
            self.assertIn("| guar_U0.003_s1000_E1e6 | 0.5 | fracture | 2750.5 | 0.0128 | 0.5 | 7.4e-09 | yes |", md)
            self.assertIn("| guar_U0.0005_s1500_E1e6 | 0.15 | fracture | 4374.5 > | - | 0.5 | 2e-08 | no |", md)
            self.assertEqual(md.count("| guar_U0.003_s1000_E1e6 | 0.15 |"), 1)
            self.assertGreater(os.path.getsize(os.path.join(out, "map_tables_map.png")), 1000)
            # bad use: a clear error naming the option
            for extra, word in ((["--tables", os.path.join(tmp, "rate_scale0.15_similar.md")], "column"),
                                (["--tables", os.path.join(tmp, "none.csv")], "none.csv")):
                r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "studies", "study.py"),
                                    "map", "--out", out] + extra, capture_output=True, text=True, timeout=120)
                self.assertNotEqual(r.returncode, 0)
                self.assertIn("--tables", r.stderr)
                self.assertIn(word, r.stderr)
            r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "studies", "study.py"),
                                "rate", "--tables", a, "--out", out], capture_output=True, text=True, timeout=120)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--tables is for the map study only", r.stderr)


class EndToEnd(unittest.TestCase):
    def test_two_cases_at_once_with_their_own_permeability(self):
        if LMP is None:
            self.skipTest("no lmp_cfddem given")
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [sys.executable, os.path.join(ROOT, "tools", "studies", "study.py"),
                   "validation", "--lmp", LMP, "--out", tmp, "--scale", "0.15",
                   "--sigma3", "1000", "1500", "--U", "0.07", "--t-inject", "0.03",
                   "--jobs", "2", "--progress", "5"]
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
            self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr[-3000:])
            self.assertEqual(r.stdout.count("study: start"), 4)     # 2 samples k, 2 injections
            md = os.path.join(tmp, "validation_scale0.15.md")
            for suffix in (".md", ".csv", "_pressure.png", "_map.png", "_groups.png"):
                self.assertTrue(os.path.exists(md[:-3] + suffix), suffix)
            for s3 in (1000, 1500):
                perm = permeability.analyse(SceneLog(os.path.join(
                    tmp, "scale_0.15", f"perm_s{s3}_E1e6", "log.lammps")))
                inj = os.path.join(tmp, "scale_0.15_dtR0.177_every10", f"guar_U0.07_s{s3}_E1e6")
                log = SceneLog(*study.injection_logs(inj))
                g = groups.analyse(log, k=perm["k"])
                # the table's Pi2 is the one of the measured k, not of Table 2's (the runs are
                # too short for a peak, so 1/Pi1 is not given)
                row = [line for line in read(md).splitlines() if line.startswith(f"| guar_U0.07_s{s3}_")][0]
                cells = [c.strip() for c in row.strip().strip("|").split("|")]
                self.assertEqual(cells[12], f"{perm['k']:.4g}")
                self.assertEqual(cells[15], f"{g['Pi2']:.4g}")
                self.assertNotEqual(cells[15], f"{groups.analyse(log, k=2.23e-8)['Pi2']:.4g}")
                self.assertFalse(g["peak_confirmed"])
                self.assertEqual((cells[3][-1], cells[11], cells[14]), (">", "-", "-"))
                self.assertEqual(cells[2], "0.03")
            # a rerun runs nothing and writes the same table
            before = read(md)
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stdout[-2000:])
            self.assertNotIn("study: start", r.stdout)
            after = read(md)
            self.assertEqual(before.split("\n", 3)[3], after.split("\n", 3)[3])


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        LMP = sys.argv.pop(1)
    unittest.main()
