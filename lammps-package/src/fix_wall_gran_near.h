// fix ID group wall/gran/near ARGS: LAMMPS's fix wall/gran (the same arguments, the same
// contact models, the same per-atom contact history and restart records) whose force loop
// visits only the atoms that can touch the wall before the next neighbor list build, instead
// of every atom of the group at every step. For the fixed plane walls (xplane, yplane,
// zplane, optionally with shear); the other cases run LAMMPS's own loop. A restart file
// written with a fix wall/gran of the same ID gives this fix its contact history. See
// doc/fix_wall_gran_near.md.
#ifndef CFDDEM_FIX_WALL_GRAN_NEAR_H
#define CFDDEM_FIX_WALL_GRAN_NEAR_H

#include "fix_wall_gran.h"

#include <vector>

namespace LAMMPS_NS {

class FixWallGranNear : public FixWallGran {
 public:
  FixWallGranNear(class LAMMPS *, int, char **);
  void init() override;
  void post_force(int) override;
  double compute_scalar() override;

 private:
  // The near list: the local atoms of the group whose distance to the wall was at most their
  // contact reach plus one neighbor skin when it was made (atoms move at most half a skin
  // between list builds). Made again at every setup and neighbor list build.
  std::vector<int> near_;
  bool near_enabled_ = false;
  bool near_valid_ = false;
  bigint near_build_ = -1;    // neighbor->lastcall when near_ was made
  void refresh_near();
  double contact_reach(int i);
  double signed_distance(const double *xi, double wlo, double whi) const;
  void take_wall_gran_history();
};

}    // namespace LAMMPS_NS

#endif
