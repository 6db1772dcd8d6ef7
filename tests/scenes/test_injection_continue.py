#!/usr/bin/python3
"""An injection continued from its own restart file gives the run it continues.

The reduced injection scene (scale 0.15, guar, U 7e-2 m/s, the sample prepared once) runs
0.1 s of injection straight (the peak at about 0.05 s), with restart files every 1000 DEM steps; a second run reads
the restart file at 0.07 s (`-var continue yes -var resume FILE`) and goes on to the
same end. Asserted: the continued log says where it resumed; the two logs read together
(tools/analysis/scene_log.py: the continuation replaces the rows from its restart step) have
the straight run's steps and injection times exactly, its bond counts exactly and its inlet
pressure within 1e-3 relative; the running maximum carried through the restart (the scene's
printed P_max) equals the straight run's within 1e-3. (Not to round-off: a run's setup
computes the velocity-dependent forces, contact damping and drag, with full-step instead of
half-step velocities, so even the same run split in two at that step moves the pressure by
5.7e-5 relative 100 steps later; the restart adds 4e-6 to that. The restart itself is
checked bit for bit in the fix's unit tests, where both runs have the same setups.) The fluid
snapshots' index fluid.pvd of the continued run lists the same series as the straight run's.
A finished run asked again for a longer injection (tools/studies/run_injection.py with a
larger t_inject) is continued from its newer restart file to the new end: its logs then hold
the straight run's steps up to that end, and a third call with the same t_inject runs nothing.

Usage: test_injection_continue.py LMP_CFDDEM
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, ROOT)  # the repository root: the `tools` package
from tools.analysis.scene_log import SceneLog  # noqa: E402
import injection_scene  # noqa: E402

LMP = None


def run(out, log, extra, what):
    pairs = [("scale", "0.15"), ("U", "0.07"), ("dump_every", "1000")] + list(zip(extra[1::3], extra[2::3]))
    injection_scene.run(LMP, out, pairs, log=log, what=what)


def extend(out, t_inject):
    """tools/studies/run_injection.py on OUT (holding bonded.restart) to t_inject s."""
    cmd = [sys.executable, os.path.join(ROOT, "tools", "studies", "run_injection.py"), "--out", out,
           "--lmp", LMP, "--restart-every", "1000", "--var", "scale", "0.15", "--var", "U", "0.07",
           "--var", "dump_every", "1000", "--inject-var", "t_inject", t_inject]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        raise AssertionError(f"run_injection to {t_inject} s failed:\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    return proc.stdout


class Continuation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmpdir = tempfile.TemporaryDirectory()
        tmp = os.environ.get("KEEP_DIR", cls.tmpdir.name)
        sample = os.path.join(tmp, "bonded.restart")
        run(tmp, os.path.join(tmp, "log.prep"), ["-var", "stage", "prepare", "-var", "sample", sample],
            "the sample")
        base = ["-var", "stage", "inject", "-var", "sample", sample, "-var", "restart_every", "1000"]
        common = base + ["-var", "t_inject", "0.1"]
        straight = os.path.join(tmp, "straight")
        os.mkdir(straight)
        run(straight, os.path.join(straight, "log.lammps"), common, "the straight run")
        # an interrupted run: the same command stopped 400 steps after the restart file of
        # the seventh multiple of 1000 steps (as if killed there; its log has those rows)
        with open(os.path.join(straight, "inject.state")) as f:
            state = f.read()
        step0 = int(float(state.split("variable step0 equal")[1].split()[0]))
        mid = (step0 // 1000 + 7) * 1000    # past the peak (about 0.05 s)
        restart = os.path.join(tmp, f"mid.{mid}.restart")
        cut = os.path.join(tmp, "cut")
        os.mkdir(cut)
        run(cut, os.path.join(cut, "log.lammps"),
            base + ["-var", "t_inject", f"{(mid - step0 + 400) * 1e-5:.6g}"], "the interrupted run")
        newer = max((os.path.join(cut, f) for f in ("inject.a.restart", "inject.b.restart")),
                    key=os.path.getmtime)
        shutil.copy(newer, restart)
        run(cut, os.path.join(cut, "log.2"),
            common + ["-var", "continue", "yes", "-var", "resume", restart], "the continued run")
        # a finished run to 0.03 s, asked again for 0.05 s (the sample copied in: no preparation)
        ext = os.path.join(tmp, "extended")
        os.mkdir(ext)
        shutil.copy(sample, os.path.join(ext, "bonded.restart"))
        cls.ext_calls = [extend(ext, t) for t in ("0.03", "0.05", "0.05")]
        cls.ext_logs = sorted(f for f in os.listdir(ext) if f.startswith("log.inject."))
        cls.ext = SceneLog(*[os.path.join(ext, f) for f in cls.ext_logs])
        cls.step0, cls.mid = step0, mid
        cls.straight, cls.cut = straight, cut
        cls.a = SceneLog(os.path.join(straight, "log.lammps"))
        cls.b2 = SceneLog(os.path.join(cut, "log.2"))
        cls.m = SceneLog(os.path.join(cut, "log.lammps"), os.path.join(cut, "log.2"))

    @classmethod
    def tearDownClass(cls):
        cls.tmpdir.cleanup()

    def test_the_continuation_says_where_it_resumed(self):
        resumed = self.b2.param("resumed_at")
        self.assertLess(abs(resumed - (self.mid - self.step0) * 1e-5), 1e-9,
                        f"resumed at {resumed} s of injection (step {self.mid})")

    def test_merged_logs_have_the_straight_runs_steps_and_times(self):
        self.assertEqual(self.a.column("Step"), self.m.column("Step"))
        ta, tm = self.a.time(), self.m.time()
        self.assertEqual(len(ta), len(tm))
        self.assertLess(max(abs(x - y) for x, y in zip(ta, tm)), 1e-12)

    def test_pressure_and_bond_counts_follow_the_straight_run(self):
        for col, tol in (("v_p_inlet", 1e-3), ("v_bonds_broken", 0.0), ("v_bonds_intact", 0.0)):
            va, vm = self.a.column(col), self.m.column(col)
            self.assertEqual(len(va), len(vm), col)
            dev = max((abs(x - y) / max(abs(x), 1.0) for x, y in zip(va, vm) if x == x), default=1.0)
            self.assertLessEqual(dev, tol, f"{col}: max relative deviation {dev:.2g}")

    def test_the_fluid_index_covers_the_whole_continued_run(self):
        # fluid.pvd of the continued run lists the first part's snapshots up to its restart
        # file and the continuation's after it: the same series as the straight run's
        def listed(folder):
            root = ET.parse(os.path.join(folder, "fluid.pvd")).getroot()
            return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
        a, m = listed(self.straight), listed(self.cut)
        self.assertGreater(len(a), 5)
        self.assertEqual([f for _, f in a], [f for _, f in m])
        self.assertLess(max(abs(x - y) for (x, _), (y, _) in zip(a, m)), 1e-9)
        for _, f in m:
            self.assertTrue(os.path.exists(os.path.join(self.cut, f)), f)

    def test_a_finished_run_asked_for_longer_is_continued_to_the_new_end(self):
        self.assertEqual(self.ext_logs, ["log.inject.1", "log.inject.2"])
        self.assertIn("continuing the finished run to t_inject 0.05 s", self.ext_calls[1])
        self.assertNotIn("run_injection: " + LMP, self.ext_calls[2])    # nothing left to run
        steps = [s for s, t in zip(self.a.column("Step"), self.a.time()) if t <= 0.05 + 1e-9]
        self.assertEqual(self.ext.column("Step"), steps)
        self.assertAlmostEqual(self.ext.time()[-1], 0.05, delta=1e-9)
        self.assertEqual(self.ext.param("t_inject"), 0.05)
        pa = self.a.column("v_p_inlet")[:len(steps)]
        dev = max(abs(x - y) / max(abs(x), 1.0) for x, y in zip(pa, self.ext.column("v_p_inlet")) if x == x)
        self.assertLessEqual(dev, 1e-3, f"p_inlet: max relative deviation {dev:.2g}")

    def test_the_running_maximum_is_carried(self):
        pa, pm = self.a.result("P_max"), self.b2.result("P_max")
        self.assertLess(abs(pa / pm - 1), 1e-3, f"P_max {pm} continued, {pa} Pa straight")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    LMP = os.path.abspath(sys.argv.pop(1))
    unittest.main()
