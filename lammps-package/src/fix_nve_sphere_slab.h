// fix ID group nve/sphere/slab: the velocity-Verlet update of LAMMPS's fix nve/sphere for
// finite-size spheres with the z component of the force left out, in one pass over the atoms
// per half step. It does what `fix setforce NULL NULL 0.0` (after every fix that adds forces)
// followed by `fix nve/sphere` does, to the last bit, for a layer of grains held in its plane:
// v_z keeps its value, z moves with it (not at all from rest), the spin takes all three
// torque components. See doc/fix_nve_sphere_slab.md.
#ifndef CFDDEM_FIX_NVE_SPHERE_SLAB_H
#define CFDDEM_FIX_NVE_SPHERE_SLAB_H

#include "fix.h"

namespace LAMMPS_NS {

class FixNVESphereSlab : public Fix {
 public:
  FixNVESphereSlab(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;

 private:
  double dtv_ = 0.0;    // s, the time step
  double dtf_ = 0.0;    // half step times the force-to-velocity factor, as fix nve
  int owned_count() const;
  void clear_z_force();
};

}    // namespace LAMMPS_NS

#endif
