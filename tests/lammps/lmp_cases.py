#!/usr/bin/python3
"""lmp_cfddem end to end in small cases, one ctest entry each (tests/lammps/tests.cmake):

  Help          `lmp_cfddem -h` lists the package's styles (LAMMPS's help exits inside its
                constructor, so lmp_cfddem prints them first);
  Restart2data  `-restart2data` of a bonded sample written with pair gran/jkr/bond gives a
                data file with atoms and velocities, and without an output name stops with
                a message (and writes no ./noinit);
  BondedShear   the DEM-only bonded shear scene, reduced (scale 0.5, about 220 particles),
                runs to its end with servo walls, bonding and loading, and breaks bonds;
  Demo          the demo of `tools/cfddem run` (the paper's base case at scale 0.15): its
                stop criterion ends it once the peak is past, and its summary gives a
                confirmed peak, after the first bond the injection broke, above sigma3,
                and Pi1, Pi2 with the permeability `tools/cfddem run` measured first on a
                sample prepared the same way, and the fracture diagnostics of its dumps
                (mechanism: grain displacement); with the injection cut to 0.05 s (before the peak) the summary says
                "no peak within the run" instead.

Usage: lmp_cases.py LMP_CFDDEM [CASE ...]   (default: all)
"""
import os
import re
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
INPUTS = os.path.join(ROOT, "inputs")
SUMMARY = os.path.join(ROOT, "tools", "summarize_log.py")
LMP = None


def lmp(args, cwd, timeout=280):
    return subprocess.run([LMP] + args, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def summary(log):
    return subprocess.run([sys.executable, SUMMARY, log], capture_output=True, text=True,
                          timeout=60).stdout


class Help(unittest.TestCase):
    def test_lists_the_package_styles(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = lmp(["-h"], tmp)
        self.assertEqual(r.returncode, 0, r.stderr[-1000:])
        for style in (r"pair +gran/jkr/bond", r"fix +wall/servo", r"compute +gran/bonds",
                      r"fix +cfd/coupling"):
            self.assertRegex(r.stdout, style, f"missing from -h: {style}")


class Restart2data(unittest.TestCase):
    def test_bonded_sample_to_data_and_missing_output_name(self):
        folder = os.path.join(INPUTS, "packing")
        with tempfile.TemporaryDirectory() as tmp:
            r = lmp(["-in", os.path.join(folder, "in.bonded_sample"), "-var", "inputdir", folder,
                     "-log", "none", "-screen", "none"], tmp)
            self.assertEqual(r.returncode, 0, r.stdout[-2000:])
            r = lmp(["-restart2data", "bonded.restart", "bonded.data"], tmp)
            text = r.stdout + r.stderr
            self.assertEqual(r.returncode, 0, text[-2000:])
            self.assertIn("restoring pair style gran/jkr/bond", text)
            with open(os.path.join(tmp, "bonded.data")) as f:
                data = f.read()
            self.assertRegex(data, r"(?m)^[1-9][0-9]* atoms$")
            self.assertRegex(data, r"(?m)^Atoms # sphere")
            self.assertRegex(data, r"(?m)^Velocities")
            r = lmp(["-restart2data", "bonded.restart"], tmp)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("restart2data needs an output file", r.stdout + r.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "noinit")))


def demo_summary(test, script, extra):
    """Run inputs/demo/SCRIPT with -var pairs `extra` in a fresh folder; its log's summary."""
    folder = os.path.join(INPUTS, "demo")
    with tempfile.TemporaryDirectory() as tmp:
        r = lmp(["-in", os.path.join(folder, script), "-var", "inputdir", folder, "-screen", "none"]
                + extra, tmp)
        test.assertEqual(r.returncode, 0, r.stdout[-2000:])
        return summary(os.path.join(tmp, "log.lammps"))


class BondedShear(unittest.TestCase):
    def test_reduced_scene_breaks_bonds(self):
        text = demo_summary(self, "in.bonded_shear", ["-var", "scale", "0.5"])
        self.assertRegex(text, r"summary: bonds broken [1-9]", text)


def cfddem_run(test, extra):
    """`tools/cfddem run` of the demo with the build of LMP as it is (no build step), in a
    fresh folder: what it prints."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, CFDDEM_BUILD_DIR=os.path.dirname(LMP), CFDDEM_OUT=tmp,
                   CFDDEM_NO_BUILD="1")
        r = subprocess.run([os.path.join(ROOT, "tools", "cfddem"), "run"] + extra, env=env,
                           capture_output=True, text=True, timeout=280)
        test.assertEqual(r.returncode, 0, (r.stdout + r.stderr)[-3000:])
        test.assertTrue(os.path.exists(os.path.join(tmp, "permeability", "log.lammps")))
        return "\n".join(line for line in r.stdout.splitlines()
                         if line.startswith(("summary:", "cfddem:")))


class Demo(unittest.TestCase):
    def test_demo_runs_to_its_peak(self):
        text = cfddem_run(self, ["-screen", "none"])
        # Pi1 and Pi2 from the permeability measured on the demo's sample first, not Table 2's
        k = re.search(r"cfddem: permeability k = ([0-9.eE+-]+) m\^2", text)
        self.assertIsNotNone(k, text)
        self.assertNotAlmostEqual(float(k.group(1)) / 2.23e-8, 1.0, places=2)
        self.assertIn(f"k = {float(k.group(1)):.6g} m^2 (measured on the sample)", text)
        self.assertRegex(text, r"summary: Pi1 = [0-9.eE+-]+  1/Pi1 = [0-9.eE+-]+  Pi2 = ", text)
        # the diagnostics from its dumps: guar displaces the grains at the wellbore (the paper's
        # mechanism for guar; the cleared share is well above the 0.25 that separates it from
        # infiltration)
        self.assertRegex(text, r"summary: fracture: grain-free cavity .* mechanism grain "
                         r"displacement", text)
        m = re.search(r"summary: peak injection pressure P_peak = ([0-9.eE+-]+) Pa at t = "
                      r"([0-9.eE+-]+) s \(past", text)
        self.assertIsNotNone(m, text)
        t_break = re.search(r"summary: first bond broken by the injection: t = ([0-9.eE+-]+) s", text)
        self.assertIsNotNone(t_break, text)
        # a fracture peak: bonds break before it, and the fluid holds more than the confinement
        self.assertLess(float(t_break.group(1)), float(m.group(2)), text)
        self.assertGreater(float(m.group(1)), 1000.0, text)      # sigma3 of the demo, Pa
        self.assertRegex(text, r"summary: regime \(from the run\): fracture", text)

    def test_demo_cut_before_its_peak_has_none(self):
        text = demo_summary(self, "in.demo", ["-var", "t_inject", "0.05"])
        self.assertRegex(text, r"summary: no peak within the run: the pressure is highest at "
                         r"t = 0.05 s", text)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    LMP = os.path.abspath(sys.argv.pop(1))
    unittest.main()
