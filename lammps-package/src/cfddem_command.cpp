#include "cfddem_command.h"

#include "cfddem_lammps.h"
#include "style_registry.h"

#include "comm.h"
#include "error.h"
#include "utils.h"

#include <cstring>

using namespace LAMMPS_NS;

void CfddemCommand::command(int narg, char **arg)
{
  if (narg != 1)
    error->all(FLERR, "cfddem: expected one argument (use 'cfddem register' or 'cfddem styles')");
  if (strcmp(arg[0], "register") == 0) {
    const int count = cfddem_register(lmp);
    if (comm->me == 0) utils::logmesg(lmp, "cfddem: registered {} styles\n", count);
  } else if (strcmp(arg[0], "styles") == 0) {
    if (comm->me == 0) {
      std::string text = "cfddem styles:\n";
      for (const auto &entry : cfddem::style_registry())
        text += fmt::format("  {:8} {:18} {}\n", cfddem::style_kind_name(entry.kind), entry.name, entry.info);
      utils::logmesg(lmp, text);
    }
  } else {
    error->all(FLERR, "cfddem: unknown argument '{}' (use register or styles)", arg[0]);
  }
}
