// fix nve/sphere/slab: nve/sphere with the z force left out, one pass per half step.
//
// Bit for bit the arithmetic of LAMMPS's fix nve/sphere (29 Sep 2021): per atom the velocity
// kick dtf/m and the spin kick (dtf/0.4)/(r^2 m), each a division of the same operands in the
// same order, added to v and omega as products with the force and torque. Two things make it
// cheaper than nve/sphere plus setforce: the divisions of a block of atoms are done first, in
// a loop the compiler vectorises (an IEEE division gives the same bits in a vector lane), and
// the z force is not read, so no separate pass of fix setforce zeroes it; nve/sphere's
// unused rotational energy sum is not formed.
#include "fix_nve_sphere_slab.h"
#include "style_registry.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;

CFDDEM_FIX_STYLE("nve/sphere/slab", FixNVESphereSlab,
                 "nve/sphere without the z force (setforce NULL NULL 0.0 + nve/sphere) in one pass");

namespace {

// Atoms per block of divisions: the two kick arrays stay in the L1 cache.
constexpr int kBlock = 128;
// Moment of inertia of a solid sphere over m r^2, as fix nve/sphere.
constexpr double kInertia = 0.4;

}    // namespace

FixNVESphereSlab::FixNVESphereSlab(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg > 3)
    error->all(FLERR, "fix nve/sphere/slab: unknown keyword '{}' (the fix takes no keywords: "
                      "'fix ID group nve/sphere/slab')",
               arg[3]);
  if (!atom->sphere_flag)
    error->all(FLERR, "fix nve/sphere/slab: requires atom style sphere (per-atom radius, "
                      "rmass, omega and torque)");
  time_integrate = 1;
  dynamic_group_allow = 1;
}

int FixNVESphereSlab::setmask()
{
  return FixConst::INITIAL_INTEGRATE | FixConst::FINAL_INTEGRATE;
}

void FixNVESphereSlab::init()
{
  // rRESPA would call the (empty) per-level integration of a Fix: refuse it rather than not
  // integrate at all.
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix nve/sphere/slab: run_style {} is not supported (use run_style verlet)",
               update->integrate_style);
  reset_dt();
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] == 0.0)
      error->one(FLERR, "fix nve/sphere/slab: atom {} of group {} has radius 0 (the fix needs "
                        "finite-size spheres)",
                 atom->tag[i], group->names[igroup]);
}

void FixNVESphereSlab::reset_dt()
{
  dtv_ = update->dt;
  dtf_ = 0.5 * update->dt * force->ftm2v;
}

int FixNVESphereSlab::owned_count() const
{
  return igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
}

// The forces as fix setforce NULL NULL 0.0 leaves them: z zeroed on the group's atoms, so that
// what reads f after the step (dumps, computes) sees what it saw with setforce.
void FixNVESphereSlab::clear_z_force()
{
  double **f = atom->f;
  const int *mask = atom->mask;
  const int n = owned_count();
  for (int i = 0; i < n; i++)
    if (mask[i] & groupbit) f[i][2] = 0.0;
}

void FixNVESphereSlab::setup(int)
{
  clear_z_force();
}

namespace {

// The half-step factors of atoms start .. start + count - 1: dtf/m for the velocity and
// dtf/(I/(m r^2) m r^2) for the spin (I = 0.4 m r^2, a solid sphere), in a loop of their own so
// that the divisions vectorise.
void block_factors(int start, int count, double dtf, const double *radius, const double *rmass, double *kick,
                   double *spin)
{
  const double dtfrotate = dtf / kInertia;
  for (int k = 0; k < count; k++) {
    const int i = start + k;
    kick[k] = dtf / rmass[i];
    spin[k] = dtfrotate / (radius[i] * radius[i] * rmass[i]);
  }
}

}    // namespace

void FixNVESphereSlab::initial_integrate(int)
{
  const int n = owned_count();
  if (n == 0) return;
  double *x = &atom->x[0][0];
  double *v = &atom->v[0][0];
  const double *f = &atom->f[0][0];
  double *omega = &atom->omega[0][0];
  const double *torque = &atom->torque[0][0];
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const bool every_atom = igroup == 0;    // group all: no mask test
  const double dtf = dtf_, dtv = dtv_;

  double kick[kBlock], spin[kBlock];
  for (int start = 0; start < n; start += kBlock) {
    const int count = std::min(kBlock, n - start);
    block_factors(start, count, dtf, radius, rmass, kick, spin);
    for (int k = 0; k < count; k++) {
      const int i = start + k;
      if (!every_atom && !(mask[i] & groupbit)) continue;
      double *vi = v + 3 * i, *xi = x + 3 * i, *wi = omega + 3 * i;
      const double *fi = f + 3 * i, *ti = torque + 3 * i;
      vi[0] += kick[k] * fi[0];
      vi[1] += kick[k] * fi[1];
      vi[2] += 0.0;    // nve/sphere adds the zeroed force: -0 becomes +0, nothing else changes
      xi[0] += dtv * vi[0];
      xi[1] += dtv * vi[1];
      xi[2] += dtv * vi[2];
      wi[0] += spin[k] * ti[0];
      wi[1] += spin[k] * ti[1];
      wi[2] += spin[k] * ti[2];
    }
  }
}

void FixNVESphereSlab::final_integrate()
{
  const int n = owned_count();
  if (n == 0) return;
  double *v = &atom->v[0][0];
  double *f = &atom->f[0][0];
  double *omega = &atom->omega[0][0];
  const double *torque = &atom->torque[0][0];
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const bool every_atom = igroup == 0;
  const double dtf = dtf_;

  double kick[kBlock], spin[kBlock];
  for (int start = 0; start < n; start += kBlock) {
    const int count = std::min(kBlock, n - start);
    block_factors(start, count, dtf, radius, rmass, kick, spin);
    for (int k = 0; k < count; k++) {
      const int i = start + k;
      if (!every_atom && !(mask[i] & groupbit)) continue;
      double *vi = v + 3 * i, *fi = f + 3 * i, *wi = omega + 3 * i;
      const double *ti = torque + 3 * i;
      vi[0] += kick[k] * fi[0];
      vi[1] += kick[k] * fi[1];
      vi[2] += 0.0;
      fi[2] = 0.0;
      wi[0] += spin[k] * ti[0];
      wi[1] += spin[k] * ti[1];
      wi[2] += spin[k] * ti[2];
    }
  }
}
