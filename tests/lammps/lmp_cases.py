#!/usr/bin/python3
"""lmp_cfddem end to end in small cases, one ctest entry each (tests/lammps/tests.cmake):

  Help          `lmp_cfddem -h` lists the package's styles (LAMMPS's help exits inside its
                constructor, so lmp_cfddem prints them first);
  Restart2data  `-restart2data` of a bonded sample written with pair gran/jkr/bond gives a
                data file with atoms and velocities, and without an output name stops with
                a message (and writes no ./noinit);
  BondedShear   the DEM-only bonded shear scene, reduced (scale 0.5, about 220 particles),
                runs to its end with servo walls, bonding and loading, and breaks bonds;
  DemoShort     the demo of `tools/cfddem run` (fluid injection), 0.1 s, ends normally with
                a positive peak or maximum injection pressure in its summary.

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


class DemoShort(unittest.TestCase):
    def test_demo_injection_ends_with_a_pressure(self):
        text = demo_summary(self, "in.demo", ["-var", "t_inject", "0.1"])
        m = re.search(r"summary: (peak|no peak within the run: highest) injection pressure "
                      r"([0-9.eE+-]+) Pa", text)
        self.assertIsNotNone(m, text)
        self.assertGreater(float(m.group(2)), 0.0)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    LMP = os.path.abspath(sys.argv.pop(1))
    unittest.main()
