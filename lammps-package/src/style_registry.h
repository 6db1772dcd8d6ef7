// Self-registration of the package's styles: each style's .cpp file declares itself with
// one CFDDEM_*_STYLE line, so adding a style never touches a central list.
#ifndef CFDDEM_STYLE_REGISTRY_H
#define CFDDEM_STYLE_REGISTRY_H

#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
class Pair;
class Fix;
class Compute;
}    // namespace LAMMPS_NS

namespace cfddem {

enum class StyleKind { Pair, Fix, Compute };

struct StyleEntry {
  StyleKind kind;
  std::string name;
  std::string info;
  LAMMPS_NS::Pair *(*pair_creator)(LAMMPS_NS::LAMMPS *);
  LAMMPS_NS::Fix *(*fix_creator)(LAMMPS_NS::LAMMPS *, int, char **);
  LAMMPS_NS::Compute *(*compute_creator)(LAMMPS_NS::LAMMPS *, int, char **);
};

std::vector<StyleEntry> &style_registry();
const char *style_kind_name(StyleKind kind);

struct StyleRegistrar {
  explicit StyleRegistrar(const StyleEntry &entry) { style_registry().push_back(entry); }
};

}    // namespace cfddem

#define CFDDEM_PAIR_STYLE(NAME, CLASS, INFO)                                              \
  static LAMMPS_NS::Pair *cfddem_create_##CLASS(LAMMPS_NS::LAMMPS *lmp)                   \
  {                                                                                       \
    return new CLASS(lmp);                                                                \
  }                                                                                       \
  static cfddem::StyleRegistrar cfddem_registrar_##CLASS(                                 \
      {cfddem::StyleKind::Pair, NAME, INFO, &cfddem_create_##CLASS, nullptr, nullptr})

#define CFDDEM_FIX_STYLE(NAME, CLASS, INFO)                                               \
  static LAMMPS_NS::Fix *cfddem_create_##CLASS(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) \
  {                                                                                       \
    return new CLASS(lmp, narg, arg);                                                     \
  }                                                                                       \
  static cfddem::StyleRegistrar cfddem_registrar_##CLASS(                                 \
      {cfddem::StyleKind::Fix, NAME, INFO, nullptr, &cfddem_create_##CLASS, nullptr})

#define CFDDEM_COMPUTE_STYLE(NAME, CLASS, INFO)                                           \
  static LAMMPS_NS::Compute *cfddem_create_##CLASS(LAMMPS_NS::LAMMPS *lmp, int narg,      \
                                                   char **arg)                            \
  {                                                                                       \
    return new CLASS(lmp, narg, arg);                                                     \
  }                                                                                       \
  static cfddem::StyleRegistrar cfddem_registrar_##CLASS(                                 \
      {cfddem::StyleKind::Compute, NAME, INFO, nullptr, nullptr, &cfddem_create_##CLASS})

#endif
