// Helpers of the pair gran/jkr/bond and compute gran/bonds tests, on top of lammps_runner.h
// (which runs LAMMPS, in-process or as a subprocess): comparing per-atom vectors keyed by atom
// ID, a small packing, dumps, and a plain-text reference-file format ("name id x y z" lines).
#ifndef CFDDEM_TESTS_GRAN_PAIR_HELPERS_H
#define CFDDEM_TESTS_GRAN_PAIR_HELPERS_H

#include "lammps_runner.h"

#include <array>
#include <map>
#include <string>

namespace gran_test {

using cfddem_test::PerAtom;

// max |a - b| over atoms and components divided by max |b| (0 if both vanish).
double max_rel_diff(const PerAtom &a, const PerAtom &b);

// A periodic simple-cubic packing of nx*ny*nz spheres of about 2 mm (SI units), spacing
// slightly below the diameter so axial neighbours overlap by about 1 % (20 um), positions
// jittered by up to 5 um and diameters by 0.1 %, so every axial pair overlaps by 8 um or
// more; small random velocities and spins. Diagonal neighbours never touch, so the contact
// set stays fixed for short runs. boundary is the LAMMPS boundary command's three words (a box
// face that is not periodic cuts through the outer particles). With ntypes = 2 the atoms of
// even ID are type 2: for odd nx and ny a 3D checkerboard, so contacts join types 1 and 2
// except across the periodic seams, which join equal types. Ends before pair_style.
std::string packing_setup(int nx, int ny, int nz, bool newton, double speed = 1e-3,
                          const std::string &boundary = "p p p", int ntypes = 1);

// Pair style lines with the pair_coeff words of the tests.
std::string pair_lines(const std::string &style, const std::string &coeff_words);

// A text dump of write_dump custom (columns "id" then any others) as blocks of three columns
// keyed by the first column's name ("fx", "tqx", ...). Throws when it cannot be read.
std::map<std::string, PerAtom> read_dump(const std::string &path);

// Reference files: lines "<block> <id> <x> <y> <z>", '#' comments (header: comment lines
// saying where the values come from, written first).
void write_reference(const std::string &path, const std::map<std::string, PerAtom> &blocks,
                     const std::string &header);
std::map<std::string, PerAtom> read_reference(const std::string &path);

}    // namespace gran_test

#endif
