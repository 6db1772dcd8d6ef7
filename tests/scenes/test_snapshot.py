#!/usr/bin/python3
"""Unit tests of tools/analysis/plot_snapshot.py on a synthetic run folder.

The folder, as tools/studies/run_injection.py leaves it (no LAMMPS needed):
  inject.state, log.inject.1  step0 1000, dt 1e-3 s: step S is at t = (S - 1000) 1e-3 s;
                              the first bond broken by the injection at t = 0.03 s, the
                              inlet pressure peaks at t = 0.07 s (5000 Pa, then falls to
                              3000 Pa: a confirmed peak), the last row at t = 0.1 s;
  atoms.900.dump              before the injection (every particle 0.5 mm higher): never the
                              reference;
  atoms.1000/1040/1080.dump   t = 0, 0.04, 0.08 s; a 4 x 3 lattice of 1 mm grains 2 mm apart
                              (ids 1-12 row by row), rows in other orders than by id;
                              id 5 is moved by (1, 0) mm at 0.04 s and by (3, 4) mm (5 mm)
                              at 0.08 s, id 7 by (0, -2) mm at both; broken-bond counts
                              (c_bonds): ids 2 and 9 have 1 from the start, id 9 has 2 from
                              0.04 s on, id 5 has 2 at 0.08 s. Columns vz and f_cfd[1] carry
                              other numbers;
  fluid.pvd, fluid_*.vti      snapshots of steps 1000, 1040, 1080 (t = 0, 0.04, 0.08 s) listed
                              at the fluid's times 0.0005, 0.0405, 0.0805 s (one fluid step
                              ahead, as fix cfd/coupling writes them), a 4 x 3 cell field
                              mu[j][i] = 10^i 2^j Pa s.
So at 0.08 s the displacements are 5 mm (id 5), 2 mm (id 7), 0 elsewhere; lost bonds since the
reference: ids 5 and 9; broken at the reference: ids 2 and 9.
"""
import io
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stdout

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, ROOT)  # the repository root: the `tools` package

import numpy as np  # noqa: E402

from tools.analysis import plot_snapshot  # noqa: E402
from tools.analysis.fluid_vtk import ImageData  # noqa: E402
from tools.analysis.plot_snapshot import SnapshotError  # noqa: E402

STEP0, DT = 1000, 1e-3
MM = 1e-3

LOG = """LAMMPS (test)
cfddem: param fluid guar K 11 n 0.41 U 0.1 l 0.002 b 0.002 sigma3 1000 E 1e6
cfddem: param k 1e-8 phi_i 0.6 scale 0.0133333333333 dt 0.001 every 10 t0 0 step0 1000
cfddem: param y_in_lo 0.002 y_in_hi 0.004 vtk fluid.pvd
Step Time v_p_inlet v_bonds_intact v_bonds_broken
"""
PRESSURE = [0, 1000, 2000, 3000, 4000, 4500, 4800, 5000, 4000, 3000, 3000]
BROKEN = [0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2]


def lattice():
    """{id: [x, y]} in m of the 4 x 3 lattice."""
    return {1 + i + 4 * j: [(1 + 2 * i) * MM, (1 + 2 * j) * MM] for j in range(3) for i in range(4)}


def dump_text(step, pos, bonds, order):
    """A custom dump of the particles `pos` with rows in the order of ids `order`."""
    ids = order
    rows = [f"{a} 1 {pos[a][0]:.9g} {pos[a][1]:.9g} 0.001 0.001 0.01 0.02 {0.1 * a + step:g} "
            f"{bonds.get(a, 0)} {3.5 * a:g} 0.25" for a in ids]
    return "\n".join([
        "ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(ids)),
        "ITEM: BOX BOUNDS ff ff ff", "0 0.008", "0 0.006", "0 0.002",
        "ITEM: ATOMS id type x y z radius vx vy vz c_bonds f_cfd[1] f_cfd[2]"] + rows) + "\n"


def vti_text():
    mu = " ".join(f"{10.0 ** i * 2.0 ** j:g}" for j in range(3) for i in range(4))
    return f"""<?xml version="1.0"?>
<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian">
  <ImageData WholeExtent="0 4 0 3 0 1" Origin="0 0 0" Spacing="0.002 0.002 0.002">
    <Piece Extent="0 4 0 3 0 1">
      <CellData Scalars="p" Vectors="u">
        <DataArray type="Float64" Name="alpha" format="ascii">{" ".join(["0.5"] * 12)}</DataArray>
        <DataArray type="Float64" Name="mu" format="ascii">{mu}</DataArray>
      </CellData>
    </Piece>
  </ImageData>
</VTKFile>
"""


def write_run(folder, dumps=True, fluid=True, pressure=PRESSURE, broken=BROKEN):
    os.makedirs(folder, exist_ok=True)

    def put(name, text):
        with open(os.path.join(folder, name), "w") as f:
            f.write(text)
    rows = "".join(f"{STEP0 + 10 * r} {10 * r * DT:g} {p} {100 - b} {b}\n"
                   for r, (p, b) in enumerate(zip(pressure, broken)))
    put("log.inject.1", LOG + rows + "Loop time of 1 on 1 procs for 100 steps with 12 atoms\n")
    put("inject.state", f"variable t_start equal 0\nvariable step0 equal {STEP0}\n")
    if dumps:
        start = {2: 1, 9: 1}
        early = {a: [x, y + 0.5 * MM] for a, (x, y) in lattice().items()}
        ids = sorted(lattice())
        put("atoms.900.dump", dump_text(900, early, {}, ids))
        put("atoms.1000.dump", dump_text(1000, lattice(), start, ids[::-1]))
        shuffled = ids[1::2] + ids[::2]
        mid = lattice()
        mid[5][0] += 1 * MM
        mid[7][1] -= 2 * MM
        put("atoms.1040.dump", dump_text(1040, mid, {2: 1, 9: 2}, shuffled))
        last = lattice()
        last[5][0] += 3 * MM
        last[5][1] += 4 * MM
        last[7][1] -= 2 * MM
        put("atoms.1080.dump", dump_text(1080, last, {2: 1, 5: 2, 9: 2}, shuffled))
    if fluid:
        entries = "".join(f'    <DataSet timestep="{(s - STEP0) * DT + 0.0005:g}" group="" '
                          f'part="0" file="fluid_{s}.vti"/>\n' for s in (1000, 1040, 1080))
        put("fluid.pvd", '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
            f"  <Collection>\n{entries}  </Collection>\n</VTKFile>\n")
        for s in (1000, 1040, 1080):
            put(f"fluid_{s}.vti", vti_text())
    return folder


def make(folder, at, **kw):
    """plot_snapshot.make with its messages captured: (figures, printed text)."""
    out = io.StringIO()
    with redirect_stdout(out):
        made = plot_snapshot.make(folder, at, out=os.path.join(folder, "png"), **kw)
    return made, out.getvalue()


def by_id(fig, name):
    return dict(zip(fig["id"].tolist(), fig[name].tolist()))


class Snapshot(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run = write_run(os.path.join(self.tmp.name, "case"))

    def tearDown(self):
        self.tmp.cleanup()

    def particles(self, at, **kw):
        made, _ = make(self.run, [at], what=["particles"], **kw)
        self.assertEqual(len(made), 1)
        return made[0]

    def test_displacement_since_the_first_injection_dump(self):
        fig = self.particles("end")
        self.assertEqual(os.path.basename(fig["source"]), "atoms.1080.dump")
        disp = by_id(fig, "disp")
        self.assertAlmostEqual(disp[5], 5 * MM, places=9)
        self.assertAlmostEqual(disp[7], 2 * MM, places=9)
        for a in set(disp) - {5, 7}:
            self.assertAlmostEqual(disp[a], 0.0, places=12, msg=f"id {a}")
        mid = by_id(self.particles("0.04"), "disp")
        self.assertAlmostEqual(mid[5], 1 * MM, places=9)
        self.assertAlmostEqual(mid[7], 2 * MM, places=9)

    def test_bed_frame_takes_out_the_median_motion(self):
        # every particle moved 2 mm along -x too: in the bed's frame only ids 5 and 7 moved
        for name in ("atoms.1040.dump", "atoms.1080.dump"):
            path = os.path.join(self.run, name)
            with open(path) as f:
                lines = f.read().splitlines()
            at = lines.index("ITEM: ATOMS id type x y z radius vx vy vz c_bonds f_cfd[1] f_cfd[2]")
            for k in range(at + 1, len(lines)):
                w = lines[k].split()
                w[2] = f"{float(w[2]) - 2 * MM:.9g}"
                lines[k] = " ".join(w)
            with open(path, "w") as f:
                f.write("\n".join(lines) + "\n")
        box = by_id(self.particles("end"), "disp")
        self.assertAlmostEqual(box[1], 2 * MM, places=9)
        bed = by_id(self.particles("end", frame="bed"), "disp")
        self.assertAlmostEqual(bed[5], 5 * MM, places=9)
        self.assertAlmostEqual(bed[7], 2 * MM, places=9)
        self.assertAlmostEqual(bed[1], 0.0, places=9)

    def test_broken_flags(self):
        fig = self.particles("end")
        since, before = by_id(fig, "since"), by_id(fig, "before")
        self.assertEqual({a for a, f in since.items() if f}, {5, 9})
        self.assertEqual({a for a, f in before.items() if f}, {2, 9})
        mid = by_id(self.particles("0.04"), "since")
        self.assertEqual({a for a, f in mid.items() if f}, {9})

    def test_named_times_pick_the_nearest_dump(self):
        made, text = make(self.run, ["peak", "first-break", "end"], what=["particles"])
        picks = [(m["label"], m["requested"], os.path.basename(m["source"]), m["time"]) for m in made]
        self.assertEqual([p[0] for p in picks], ["peak", "first-break", "end"])
        self.assertAlmostEqual(picks[0][1], 0.07)
        self.assertEqual(picks[0][2], "atoms.1080.dump")
        self.assertAlmostEqual(picks[1][1], 0.03)
        self.assertEqual(picks[1][2], "atoms.1040.dump")
        self.assertAlmostEqual(picks[2][1], 0.1)
        self.assertEqual(picks[2][2], "atoms.1080.dump")
        self.assertIn("peak (t = 0.07 s): dump atoms.1080.dump at t = 0.08 s", text)

    def test_nearest_not_the_last_before(self):
        self.assertEqual(os.path.basename(self.particles("0.025")["source"]), "atoms.1040.dump")
        self.assertEqual(os.path.basename(self.particles("0.015")["source"]), "atoms.1000.dump")
        self.assertEqual(os.path.basename(self.particles("0.07")["source"]), "atoms.1080.dump")

    def test_fluid_snapshot_by_its_step(self):
        # 0.0602 s: step 1080 (0.08 s) is nearer than step 1040 (0.04 s), though by the
        # fluid's own time in fluid.pvd (0.0805, 0.0405 s) it would be the other way round
        made, text = make(self.run, ["0.0602"], what=["mu"])
        self.assertEqual(os.path.basename(made[0]["source"]), "fluid_1080.vti")
        self.assertAlmostEqual(made[0]["time"], 0.08)
        self.assertIn("fluid snapshot fluid_1080.vti at t = 0.08 s (fluid time 0.0805 s in "
                      "fluid.pvd)", text)

    def test_fluid_snapshot_missing_from_the_index(self):
        # a continued run rewrites fluid.pvd with its own snapshots only
        pvd = os.path.join(self.run, "fluid.pvd")
        with open(pvd) as f:
            lines = [line for line in f if "fluid_1000" not in line and "fluid_1040" not in line]
        with open(pvd, "w") as f:
            f.writelines(lines)
        made, text = make(self.run, ["0.035"], what=["mu"])
        self.assertEqual(os.path.basename(made[0]["source"]), "fluid_1040.vti")
        self.assertIn("fluid_1040.vti at t = 0.04 s (not in fluid.pvd)", text)

    def test_mu_field_orientation_and_scale(self):
        xe, ye, mu = plot_snapshot.mu_grid(ImageData(os.path.join(self.run, "fluid_1040.vti")))
        np.testing.assert_allclose(xe, [0, 2, 4, 6, 8])
        np.testing.assert_allclose(ye, [0, 2, 4, 6])
        self.assertEqual(mu.shape, (3, 4))
        self.assertAlmostEqual(mu[2, 1], 40.0)      # row j = 2, column i = 1: 10 * 4
        self.assertAlmostEqual(mu[0, 3], 1000.0)
        self.assertEqual(plot_snapshot.mu_limits(mu), (1.0, 4000.0))
        self.assertEqual(plot_snapshot.mu_limits(mu, (2.0, 50.0)), (2.0, 50.0))

    def test_pngs_written(self):
        made, _ = make(self.run, ["peak", "end"], outlines=True)
        names = sorted(os.path.basename(m["png"]) for m in made)
        self.assertEqual(names, ["case_mu_end.png", "case_mu_peak.png",
                                 "case_particles_end.png", "case_particles_peak.png"])
        for m in made:
            with open(m["png"], "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        out = os.path.join(self.tmp.name, "cli")
        with redirect_stdout(io.StringIO()):
            rc = plot_snapshot.main([self.run, "--at", "0.04", "--out", out, "--name", "x",
                                     "--window", "5", "--dmax", "3"])
        self.assertEqual(rc, 0)
        self.assertEqual(sorted(os.listdir(out)), ["x_mu_t0.04.png", "x_particles_t0.04.png"])

    def test_reference_note_when_no_dump_at_the_start(self):
        os.remove(os.path.join(self.run, "atoms.1000.dump"))
        fig, text = make(self.run, ["end"], what=["particles"])
        self.assertIn("no dump at the injection start", text)
        self.assertIn("atoms.1040.dump (t = 0.04 s)", text)
        disp = by_id(fig[0], "disp")
        self.assertAlmostEqual(disp[5], 20 ** 0.5 * MM, places=9)    # (1, 0) -> (3, 4) mm
        self.assertAlmostEqual(disp[7], 0.0, places=12)

    def assertError(self, folder, at, words, **kw):
        with self.assertRaises(SnapshotError) as e:
            make(folder, at, **kw)
        for w in words:
            self.assertIn(w, str(e.exception))

    def test_errors(self):
        self.assertError(self.run, ["5"], ["--at 5", "outside the run", "0.1 s"])
        self.assertError(self.run, ["-0.01"], ["--at -0.01", "outside the run"])
        self.assertError(self.run, ["soon"], ["--at soon", "peak, end, first-break"])
        bare = write_run(os.path.join(self.tmp.name, "bare"), dumps=False, fluid=False)
        self.assertError(bare, ["end"], ["no atoms.STEP.dump", "--what particles"],
                         what=["particles"])
        self.assertError(bare, ["end"], ["no fluid_STEP.vti", "--what mu"], what=["mu"])
        rising = write_run(os.path.join(self.tmp.name, "rising"),
                           pressure=[100 * r for r in range(11)])
        self.assertError(rising, ["peak"], ["--at peak", "no peak within the run", "end"])
        # a fall with every bond intact is no fracture peak (groups.py's rule)
        intact = write_run(os.path.join(self.tmp.name, "intact"), broken=[0] * 11)
        self.assertError(intact, ["peak"], ["--at peak", "no peak within the run"])
        self.assertError(os.path.join(self.tmp.name, "none"), ["end"], ["not a folder"])


if __name__ == "__main__":
    unittest.main()
