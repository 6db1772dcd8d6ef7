#!/usr/bin/python3
"""Use the cfddem styles from Python through Debian's python3-lammps.

    /usr/bin/python3 library_example.py [path/to/libcfddem_lammps.so]

The package library is loaded with ctypes and cfddem_register() is called on the handle
of a `lammps` object; the input then uses pair gran/jkr/bond, fix wall/servo and compute
gran/bonds. A 2 mm sphere (E = 1 MPa) is pressed onto a servo wall held at a stress; the
wall force must equal the Hertz sphere-plane closed form, and two touching spheres bonded
with pair_modify bond/form yes must report one intact bond. Exit status 0 when all holds.
"""
import ctypes
import math
import os
import sys

from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, lammps


def load_package(path):
    # RTLD_GLOBAL: the styles must resolve against the same liblammps as the lammps module.
    lib = ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    lib.cfddem_register.argtypes = [ctypes.c_void_p]
    lib.cfddem_register.restype = ctypes.c_int
    return lib


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.join(here, "..", "..", "build", "libcfddem_lammps.so")
    path = argv[1] if len(argv) > 1 else os.environ.get("CFDDEM_LAMMPS_LIB", default)
    lib = load_package(path)

    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    nstyles = lib.cfddem_register(lmp.lmp)
    print(f"library_example.py: {nstyles} cfddem styles registered from {path}")
    if nstyles <= 0:
        return 1

    E, nu, radius, overlap = 1e6, 0.3, 0.001, 5e-5    # Pa, -, m, m
    lmp.commands_string(f"""
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block 0 0.01 0 0.01 0 0.002
create_box 1 box
create_atoms 1 single {radius - overlap} 0.005 0.001
create_atoms 1 single 0.00600 0.005 0.001
create_atoms 1 single 0.00799 0.005 0.001
set type 1 diameter {2 * radius}
set type 1 density 2650
pair_style gran/jkr/bond
pair_coeff * * jkr {E} 0 {nu} 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5
fix wall all wall/servo xlo 1000 particle {E} {nu} hold yes
compute bonds all gran/bonds
fix integrate all nve/sphere
timestep 1e-6
pair_modify bond/form yes
run 0
""")
    wall_force = lmp.extract_fix("wall", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 3)
    estar = E / (2.0 * (1.0 - nu * nu))    # same material for wall and particle
    hertz = 4.0 / 3.0 * estar * math.sqrt(radius) * overlap**1.5
    bonds = lmp.extract_compute("bonds", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
    intact, broken = bonds[0], bonds[1]
    print(f"library_example.py: wall force {wall_force:.9g} N, Hertz closed form {hertz:.9g} N; "
          f"bonds intact {intact:g}, broken {broken:g}")
    lmp.close()

    failures = 0
    if abs(wall_force - hertz) > 1e-12 * hertz:
        print("library_example.py: wall force differs from the Hertz closed form", file=sys.stderr)
        failures += 1
    if intact != 1.0 or broken != 0.0:
        print("library_example.py: expected one intact bond (particles 2 and 3)", file=sys.stderr)
        failures += 1
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
