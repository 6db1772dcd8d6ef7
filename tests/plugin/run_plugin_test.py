#!/usr/bin/python3
"""lammpsplugin_init: LAMMPS's own lmp (PLUGIN package) loads libcfddem_lammps.so with
`plugin load` and runs in.plugin; the output is checked against closed forms.

Usage: run_plugin_test.py LMP PLUGIN_SO INPUT [LMP_CFDDEM]
  LMP         lmp of a LAMMPS build with PLUGIN (same version and ABI as Debian's)
  PLUGIN_SO   libcfddem_lammps.so
  INPUT       tests/plugin/in.plugin
  LMP_CFDDEM  optional: the same input with the styles built in, for comparison

Checks: every style is registered through the plugin and the version matches; only one
liblammps is loaded (the one next to LMP, never Debian's); the bonded pair force follows
the JKR closed form until the bond breaks at the pull-off distance, compute gran/bonds
counts 1 intact then 1 broken; the servo wall holds 5 Pa at the Hertz overlap.
"""
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

# Values of in.plugin (SI).
E, NU, GAMMA = 1e6, 0.3, 1.0          # Pa, -, J/m^2
RADIUS = 1e-3                          # m
SIGMA, AREA = 5.0, 1e-4                # Pa, m^2 (box face y-z)
E_STAR = E / (2.0 * (1.0 - NU * NU))   # same material on both sides (pair and wall)
R_STAR = RADIUS / 2.0
STYLES = [("pair", "gran/jkr/bond"), ("fix", "wall/servo"), ("compute", "gran/bonds"),
          ("fix", "cfd/coupling")]


def close(a, b, rel, absolute=0.0):
    return abs(a - b) <= rel * abs(b) + absolute


def jkr_force(gap):
    """Bonded JKR normal force (N, repulsive > 0) at separation gap = -delta (m): the
    contact radius a = x^2 is the largest root of x^4 - 2 k R* x - R* delta = 0."""
    delta = -gap
    k = math.sqrt(math.pi * GAMMA / E_STAR)
    f = lambda x: x ** 4 - 2.0 * k * R_STAR * x - R_STAR * delta
    # f is increasing right of its minimum x_m = (k R*/2)^(1/3), negative there in the
    # stable range; bisect between x_m and 1 (f > 0).
    lo, hi = (k * R_STAR / 2.0) ** (1.0 / 3.0), 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(mid) > 0.0:
            hi = mid
        else:
            lo = mid
    a = (0.5 * (lo + hi)) ** 2
    return 4.0 * E_STAR * a ** 3 / (3.0 * R_STAR) - 4.0 * math.sqrt(math.pi * GAMMA * E_STAR * a ** 3)


def thermo_rows(text):
    """Rows (step, gap, force, intact, broken, wall position, wall stress) of all runs."""
    rows = []
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 7 and re.fullmatch(r"\d+", parts[0]):
            try:
                rows.append([int(parts[0])] + [float(p) for p in parts[1:]])
            except ValueError:
                pass
    return rows


def run(cmd, env, cwd):
    proc = subprocess.run(cmd, env=env, cwd=cwd, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=100)
    return proc.returncode, proc.stdout, proc.stderr


ARGV = None


class PluginLoad(unittest.TestCase):
    """lmp loads the plugin and runs in.plugin once (setUpClass); each test checks one part."""

    @classmethod
    def setUpClass(cls):
        lmp, plugin, inp = (os.path.abspath(p) for p in ARGV[:3])
        cls.lmp_cfddem = os.path.abspath(ARGV[3]) if len(ARGV) == 4 else None
        cls.inp = inp
        cls.lmp_dir = os.path.dirname(lmp)
        env = dict(os.environ)
        env["LD_LIBRARY_PATH"] = cls.lmp_dir + (":" + env["LD_LIBRARY_PATH"]
                                                if env.get("LD_LIBRARY_PATH") else "")
        env["LD_DEBUG"] = "libs"
        cls.env = env
        with tempfile.TemporaryDirectory() as work:
            cls.rc, cls.out, cls.err = run([lmp, "-in", inp, "-var", "load", "1", "-var", "plugin", plugin, "-log", "none"],
                                           env, work)
        print(cls.out)
        cls.rows = thermo_rows(cls.out)

    def test_plugin_registers_every_style(self):
        out = self.out
        self.assertEqual(self.rc, 0, "lmp with plugin load exits 0")
        self.assertTrue("Open of file" not in out and "symbol lookup failure" not in out,
                        "plugin opened and lammpsplugin_init found")
        for kind, name in STYLES:
            self.assertIsNotNone(re.search(r"\d+: %s style plugin %s\s*$" % (kind, re.escape(name)),
                                           out, re.M), "plugin list shows %s style %s" % (kind, name))
        self.assertEqual(len(re.findall(r"^Loading plugin: ", out, re.M)), len(STYLES),
                         "one 'Loading plugin' line per style")
        self.assertNotIn("compiled for LAMMPS version", out, "plugin and lmp have the same version")

    def test_only_the_liblammps_next_to_lmp_is_loaded(self):
        # LD_DEBUG=libs reports on stderr
        inits = sorted(set(re.findall(r"calling init: (\S*liblammps[^/\s]*)$", self.err, re.M)))
        print("liblammps initialised: %s" % inits)
        self.assertTrue(len(inits) == 1 and os.path.dirname(os.path.realpath(inits[0])) ==
                        os.path.realpath(self.lmp_dir), f"only the liblammps next to lmp: {inits}")
        self.assertIsNotNone(re.search(r"calling init: \S*libcfddem_lammps\.so$", self.err, re.M),
                             "libcfddem_lammps.so was loaded")

    def test_bond_follows_jkr_and_breaks_at_pull_off(self):
        out, rows = self.out, self.rows
        self.assertGreater(len(rows), 100, "thermo output present")
        self.assertIsNotNone(re.search(r"^after bonding: intact 1 broken 0$", out, re.M),
                             "bond/form bonds the contact (compute gran/bonds: 1 intact, 0 broken)")
        self.assertIsNotNone(re.search(r"^after pulling: intact 0 broken 1$", out, re.M),
                             "pulled apart, the bond is broken (0 intact, 1 broken)")
        delta_po = (3.0 * math.pi ** 2 * GAMMA ** 2 * R_STAR / (16.0 * E_STAR ** 2)) ** (1 / 3)
        intact = [r for r in rows if r[3] == 1 and r[4] == 0]
        broken = [r for r in rows if r[3] == 0 and r[4] == 1]
        self.assertTrue(len(intact) > 10 and len(broken) > 10, "rows with the bond intact and broken")
        last_gap, first_gap = max(r[1] for r in intact), min(r[1] for r in broken)
        self.assertTrue(last_gap <= delta_po < first_gap,
                        "bond breaks between gaps %.4g and %.4g m, JKR pull-off distance %.4g m"
                        % (last_gap, first_gap, delta_po))
        worst = max(abs(r[2] - jkr_force(r[1])) / abs(jkr_force(r[1])) for r in intact)
        self.assertLess(worst, 1e-6, "bonded force = JKR closed form")
        pull_off = 3.0 * math.pi * GAMMA * R_STAR
        tension = -min(r[2] for r in intact)
        self.assertTrue(close(tension, pull_off, 0.01),
                        "largest tension %.6g N within 1%% of the pull-off force 3 pi gamma R* = %.6g N"
                        % (tension, pull_off))
        self.assertTrue(all(r[2] == 0.0 for r in broken), "no force after the bond broke")

    def test_servo_wall_holds_its_stress_at_the_hertz_overlap(self):
        # Hertz sphere-plane overlap delta_w with 4/3 E* sqrt(R) delta_w^1.5 = SIGMA A
        self.assertTrue(self.rows, "thermo output present")
        delta_w = (3.0 * SIGMA * AREA / (4.0 * E_STAR * math.sqrt(RADIUS))) ** (2 / 3)
        final = self.rows[-1]
        self.assertTrue(close(final[6], SIGMA, 1e-6), "wall stress %.10g Pa = %g Pa" % (final[6], SIGMA))
        self.assertTrue(close(final[5] + RADIUS, delta_w, 1e-6),
                        "wall overlap %.6g m = Hertz closed form %.6g m" % (final[5] + RADIUS, delta_w))

    def test_same_thermo_as_the_styles_built_into_lmp_cfddem(self):
        if not self.lmp_cfddem:
            self.skipTest("no LMP_CFDDEM given")
        env = dict(self.env)
        env.pop("LD_DEBUG")
        with tempfile.TemporaryDirectory() as work:
            rc2, out2, _ = run([self.lmp_cfddem, "-in", self.inp, "-log", "none"], env, work)
        self.assertEqual(rc2, 0, "lmp_cfddem on the same input exits 0")
        rows2 = thermo_rows(out2)
        same = len(rows2) == len(self.rows) and all(
            close(a, b, 1e-9, 1e-18) for r, r2 in zip(self.rows, rows2) for a, b in zip(r, r2))
        self.assertTrue(same, "thermo output equals lmp_cfddem's (1e-9 relative)")


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5):
        print(__doc__)
        sys.exit(2)
    ARGV = sys.argv[1:]
    sys.exit(0 if unittest.main(argv=sys.argv[:1], exit=False, verbosity=2).result.wasSuccessful() else 1)
