#include "gran_pair_helpers.h"


#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace gran_test {

double max_rel_diff(const PerAtom &a, const PerAtom &b)
{
  double diff = 0.0, scale = 0.0;
  for (const auto &[id, vb] : b) {
    auto it = a.find(id);
    if (it == a.end()) return INFINITY;
    for (int k = 0; k < 3; k++) {
      diff = std::fmax(diff, std::fabs(it->second[k] - vb[k]));
      scale = std::fmax(scale, std::fabs(vb[k]));
    }
  }
  if (a.size() != b.size()) return INFINITY;
  return scale > 0.0 ? diff / scale : diff;
}

std::string packing_setup(int nx, int ny, int nz, bool newton, double speed,
                          const std::string &boundary, int ntypes)
{
  const double spacing = 1.98e-3;    // m, diameter 2 mm: 1 % overlap
  std::ostringstream s;
  s << std::setprecision(17);
  s << "units si\natom_style sphere\natom_modify map array\nboundary " << boundary << "\n"
    << "newton " << (newton ? "on" : "off") << "\ncomm_modify vel yes\n"
    << "region box block 0 " << nx * spacing << " 0 " << ny * spacing << " 0 " << nz * spacing
    << " units box\ncreate_box " << ntypes << " box\n";
  // one create_atoms per site: atom IDs do not depend on the number of ranks
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++)
        s << "create_atoms 1 single " << (i + 0.5) * spacing << ' ' << (j + 0.5) * spacing << ' '
          << (k + 0.5) * spacing << " units box\n";
  if (ntypes == 2) s << "group even id 2:" << nx * ny * nz << ":2\nset group even type 2\n";
  s
    << "displace_atoms all random 5e-6 5e-6 5e-6 4711 units box\n"
    // per-atom uniform numbers in [-1, 1) from the atom ID: the same on any number of ranks
    // (LAMMPS's random() in atom-style variables is seeded per rank)
    << "variable h1 atom sin(id*12.9898+1.0)*43758.5453\nvariable u1 atom 2*(v_h1-floor(v_h1))-1\n"
    << "variable h2 atom sin(id*78.233+2.0)*43758.5453\nvariable u2 atom 2*(v_h2-floor(v_h2))-1\n"
    << "variable h3 atom sin(id*39.425+3.0)*43758.5453\nvariable u3 atom 2*(v_h3-floor(v_h3))-1\n"
    << "variable h4 atom sin(id*93.989+4.0)*43758.5453\nvariable u4 atom 2*(v_h4-floor(v_h4))-1\n"
    << "variable d atom 2.0e-3*(1.0+0.001*v_u1)\n"
    << "set group all diameter v_d\nset group all density 2650\n"
    << "variable vx atom " << speed << "*v_u2\n"
    << "variable vy atom " << speed << "*v_u3\n"
    << "variable vz atom " << speed << "*v_u4\n"
    << "variable wx atom " << 1e3 * speed << "*v_u3\n"
    << "variable wy atom " << 1e3 * speed << "*v_u4\n"
    << "variable wz atom " << 1e3 * speed << "*v_u2\n"
    << "velocity all set v_vx v_vy v_vz\n"
    << "set group all omega v_wx v_wy v_wz\n"
    << "neighbor 2e-4 bin\nneigh_modify delay 0 every 1 check yes\n"
    << "timestep 1e-6\nfix integrate all nve/sphere\n";
  return s.str();
}

std::string pair_lines(const std::string &style, const std::string &coeff_words)
{
  return "pair_style " + style + "\npair_coeff * * " + coeff_words + "\n";
}

std::map<std::string, PerAtom> read_dump(const std::string &path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read dump " + path);
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  std::istringstream header(line.substr(std::string("ITEM: ATOMS").size()));
  std::vector<std::string> columns;
  for (std::string word; header >> word;) columns.push_back(word);
  if (columns.empty() || columns[0] != "id" || (columns.size() - 1) % 3 != 0)
    throw std::runtime_error("dump " + path + ": expected the columns id and triples");
  std::map<std::string, PerAtom> blocks;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    int id;
    if (!(s >> id)) continue;
    for (size_t c = 1; c < columns.size(); c += 3) {
      std::array<double, 3> &v = blocks[columns[c]][id];
      s >> v[0] >> v[1] >> v[2];
    }
  }
  return blocks;
}

void write_reference(const std::string &path, const std::map<std::string, PerAtom> &blocks,
                     const std::string &header)
{
  std::ofstream out(path);
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  out << std::setprecision(17);
  for (const auto &[name, block] : blocks)
    for (const auto &[id, v] : block)
      out << name << ' ' << id << ' ' << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
}

std::map<std::string, PerAtom> read_reference(const std::string &path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read reference " + path);
  std::map<std::string, PerAtom> blocks;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string name;
    int id;
    std::array<double, 3> v;
    s >> name >> id >> v[0] >> v[1] >> v[2];
    blocks[name][id] = v;
  }
  return blocks;
}

}    // namespace gran_test
