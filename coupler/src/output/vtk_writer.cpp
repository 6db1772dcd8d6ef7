// VTK XML output of the coupler: ImageData (.vti, ASCII) snapshots and a .pvd time-series
// index (ParaView opens the .pvd as one dataset with a time axis).
#include "cfddem/coupler.h"
#include "flow/coupler_impl.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>

namespace cfddem {

namespace {

void write_array(std::ofstream &os, const char *name, int components, const std::vector<double> &values)
{
  os << "        <DataArray type=\"Float64\" Name=\"" << name << "\"";
  if (components > 1) os << " NumberOfComponents=\"" << components << "\"";
  os << " format=\"ascii\">\n";
  // Every digit of the Float64 values: a file read back holds the solver's values (runs on
  // different rank counts agree to round-off, which 10 digits would hide).
  const auto precision = os.precision(std::numeric_limits<double>::max_digits10);
  for (std::size_t i = 0; i < values.size(); ++i) os << (i % 6 == 0 ? "          " : " ") << values[i]
                                                    << (i % 6 == 5 || i + 1 == values.size() ? "\n" : "");
  os << "        </DataArray>\n";
  os.precision(precision);
}

// XML attribute-safe file names (ParaView reads them verbatim).
std::string xml_escape(const std::string &s)
{
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      default: out += c;
    }
  }
  return out;
}

}    // namespace

void Coupler::write_vtk(const std::string &path) const
{
  // A divided grid: the whole fields on every process (collective), written by rank 0.
  const Impl &m = *impl_;
  std::vector<double> fields[5];
  if (m.halo) {
    fields[0] = flow::whole_field(m, void_fraction(), -1);
    fields[1] = flow::whole_field(m, cell_velocity(), -1, 3);
    fields[2] = flow::whole_field(m, pressure(), -1);
    fields[3] = flow::whole_field(m, viscosity(), -1);
    fields[4] = flow::whole_field(m, shear_rate(), -1);
    int rank = 0;
    MPI_Comm_rank(m.comm, &rank);
    if (rank != 0) return;
  } else {
    fields[0] = void_fraction();
    fields[1] = cell_velocity();
    fields[2] = pressure();
    fields[3] = viscosity();
    fields[4] = shear_rate();
  }
  std::ofstream os(path);
  CFDDEM_CHECK(os.good(), ConfigError, "write_vtk: cannot open '" << path << "' for writing");
  const Grid &g = grid();
  os << std::setprecision(10);
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
     << "  <ImageData WholeExtent=\"0 " << g.nx() << " 0 " << g.ny() << " 0 " << g.nz() << "\" Origin=\""
     << g.lo[0] << " " << g.lo[1] << " " << g.lo[2] << "\" Spacing=\"" << g.h(0) << " " << g.h(1) << " " << g.h(2)
     << "\">\n"
     << "    <Piece Extent=\"0 " << g.nx() << " 0 " << g.ny() << " 0 " << g.nz() << "\">\n"
     << "      <CellData Scalars=\"p\" Vectors=\"u\">\n";
  write_array(os, "alpha", 1, fields[0]);
  write_array(os, "u", 3, fields[1]);
  write_array(os, "p", 1, fields[2]);
  write_array(os, "mu", 1, fields[3]);
  write_array(os, "gammadot", 1, fields[4]);
  os << "      </CellData>\n"
     << "    </Piece>\n"
     << "  </ImageData>\n"
     << "</VTKFile>\n";
  CFDDEM_CHECK(os.good(), SolverError, "write_vtk: error while writing '" << path << "'");
}

PvdWriter::PvdWriter(std::string pvd_path) : path_(std::move(pvd_path)) {}

namespace {

bool same_time(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

// The value of attribute name="..." in one XML element line, unescaped; false if absent.
bool attribute(const std::string &line, const std::string &name, std::string &value)
{
  const std::string key = " " + name + "=\"";
  const std::size_t at = line.find(key);
  if (at == std::string::npos) return false;
  const std::size_t begin = at + key.size(), end = line.find('"', begin);
  if (end == std::string::npos) return false;
  value.clear();
  for (std::size_t i = begin; i < end; ++i) {
    if (line[i] != '&') {
      value += line[i];
      continue;
    }
    static const std::pair<const char *, char> entities[] = {
        {"&amp;", '&'}, {"&quot;", '"'}, {"&lt;", '<'}, {"&gt;", '>'}};
    bool known = false;
    for (const auto &e : entities)
      if (line.compare(i, std::strlen(e.first), e.first) == 0) {
        value += e.second;
        i += std::strlen(e.first) - 1;
        known = true;
        break;
      }
    if (!known) value += '&';
  }
  return true;
}

}    // namespace

void PvdWriter::add(double time, const std::string &vti_file)
{
  for (auto &e : entries_)
    if (same_time(e.first, time)) {
      e.second = vti_file;
      return;
    }
  entries_.emplace_back(time, vti_file);
}

std::size_t PvdWriter::keep_earlier(double t)
{
  std::ifstream is(path_);
  std::vector<std::pair<double, std::string>> kept;
  std::string line, stamp, file;
  while (is && std::getline(is, line)) {
    if (line.find("<DataSet") == std::string::npos) continue;
    if (!attribute(line, "timestep", stamp) || !attribute(line, "file", file)) continue;
    char *end = nullptr;
    const double time = std::strtod(stamp.c_str(), &end);
    if (end == stamp.c_str() || !std::isfinite(time)) continue;
    if (time < t || same_time(time, t)) kept.emplace_back(time, file);
  }
  for (const auto &e : entries_) kept.push_back(e);
  entries_.clear();
  for (const auto &e : kept) add(e.first, e.second);
  return entries_.size();
}

void PvdWriter::write() const
{
  std::ofstream os(path_);
  CFDDEM_CHECK(os.good(), ConfigError, "PvdWriter: cannot open '" << path_ << "' for writing");
  os << std::setprecision(12);
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
     << "  <Collection>\n";
  for (const auto &e : entries_)
    os << "    <DataSet timestep=\"" << e.first << "\" group=\"\" part=\"0\" file=\"" << xml_escape(e.second)
       << "\"/>\n";
  os << "  </Collection>\n"
     << "</VTKFile>\n";
  CFDDEM_CHECK(os.good(), SolverError, "PvdWriter: error while writing '" << path_ << "'");
}

}    // namespace cfddem
