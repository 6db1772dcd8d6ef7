// The `cfddem` input-script command:
//   cfddem register   re-register the package's styles (needed after `clear`, which
//                     rebuilds LAMMPS's style tables from its compiled-in list)
//   cfddem styles     print the package's styles
#ifndef CFDDEM_COMMAND_H
#define CFDDEM_COMMAND_H

#include "command.h"

namespace LAMMPS_NS {

class CfddemCommand : public Command {
 public:
  explicit CfddemCommand(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
};

}    // namespace LAMMPS_NS

#endif
