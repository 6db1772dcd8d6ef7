// fix wall/gran/near: fix wall/gran with a near list for plane walls.
//
// The force of an atom on the wall comes from LAMMPS's own contact functions of the base class
// (hooke, hooke_history, hertz_history, granular) with the same arguments as its post_force
// gives them, and each atom gets at most one wall contribution, so the forces, torques and
// histories are the same bits as fix wall/gran's; only atoms that cannot reach the wall are no
// longer visited. Their history is zero, as fix wall/gran leaves it for an atom out of contact.
#include "fix_wall_gran_near.h"
#include "style_registry.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;

CFDDEM_FIX_STYLE("wall/gran/near", FixWallGranNear,
                 "fix wall/gran whose plane walls visit only the atoms near them");

namespace {

// fix wall/gran's wall kinds in this LAMMPS version (29 Sep 2021): xplane, yplane, zplane are
// 0, 1, 2 (the axis), the cylinder and the region come after them.
constexpr int kLastPlane = 2;

// The restart records of the fixes read from a restart file are protected members of Modify;
// a member pointer taken through a derived class reads them (standard C++ access rules).
struct ModifyRestartRecords : Modify {
  static char **Modify::*ids() { return &ModifyRestartRecords::id_restart_peratom; }
  static char **Modify::*styles() { return &ModifyRestartRecords::style_restart_peratom; }
  static int *Modify::*indices() { return &ModifyRestartRecords::index_restart_peratom; }
  static int *Modify::*used() { return &ModifyRestartRecords::used_restart_peratom; }
};

}    // namespace

FixWallGranNear::FixWallGranNear(LAMMPS *lmp, int narg, char **arg) : FixWallGran(lmp, narg, arg)
{
  // LAMMPS's fix wall/gran computes no scalar; this one reports how many atoms its last force
  // loop visited (the near list's length, or every local atom of the group without it).
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  take_wall_gran_history();
}

// A restart file written by a fix wall/gran of this ID (the scenes' samples) holds the contact
// history this fix keeps in the same layout: take it, as LAMMPS would for a fix of its style.
void FixWallGranNear::take_wall_gran_history()
{
  const int nrecords = modify->nfix_restart_peratom;
  if (nrecords == 0 || !use_history) return;
  char **ids = modify->*ModifyRestartRecords::ids();
  char **styles = modify->*ModifyRestartRecords::styles();
  int *indices = modify->*ModifyRestartRecords::indices();
  int *used = modify->*ModifyRestartRecords::used();
  for (int r = 0; r < nrecords; r++) {
    if (used[r] || std::strcmp(ids[r], id) != 0 || std::strcmp(styles[r], "wall/gran") != 0)
      continue;
    double **extra = atom->extra;
    const int nlocal = atom->nlocal;
    int bad = 0, bad_size = 0;
    for (int i = 0; i < nlocal && !bad; i++) {
      int m = 0;
      for (int k = 0; k < indices[r]; k++) m += static_cast<int>(extra[i][m]);
      const int size = static_cast<int>(extra[i][m]);
      if (size != size_history + 1) bad = 1, bad_size = size - 1;
    }
    int any_bad = 0;
    MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, world);
    if (any_bad)
      error->all(FLERR, "fix wall/gran/near: the restart file's fix {} (wall/gran) keeps {} "
                        "history values per atom, this wall's contact model {}: give the "
                        "model the file was written with",
                 id, bad_size, size_history);
    used[r] = 1;
    for (int i = 0; i < nlocal; i++) unpack_restart(i, indices[r]);
    restart_reset = 1;
    if (comm->me == 0)
      utils::logmesg(lmp, "fix wall/gran/near: contact history of fix {} (wall/gran) taken "
                          "from the restart file\n",
                     id);
  }
}

void FixWallGranNear::init()
{
  FixWallGran::init();
  // The list needs a wall that stays where it is (the shear keyword moves only the wall's
  // velocity), atoms that move at most half a skin between list builds, radii that do not
  // change within a run, and none of the loop's extras (rigid bodies' masses, the stored
  // per-atom contacts of the contacts keyword).
  near_enabled_ = wallstyle <= kLastPlane && !wiggle && fix_rigid == nullptr && !peratom_flag &&
      neighbor->dist_check != 0 && modify->find_fix_by_style("^adapt") < 0;
  near_valid_ = false;
}

double FixWallGranNear::contact_reach(int i)
{
  const double r = atom->radius[i];
  if (pairstyle == GRANULAR && normal_model == JKR) return r + pulloff_distance(r);
  return r;
}

// The distance fix wall/gran takes for a plane: to the nearer of lo and hi, negative towards hi.
double FixWallGranNear::signed_distance(const double *xi, double wlo, double whi) const
{
  const double del1 = xi[wallstyle] - wlo;
  const double del2 = whi - xi[wallstyle];
  return del1 < del2 ? del1 : -del2;
}

void FixWallGranNear::refresh_near()
{
  if (near_valid_ && near_build_ == neighbor->lastcall) return;
  near_.clear();
  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double skin = neighbor->skin;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double d = std::fabs(signed_distance(x[i], lo, hi));
    if (d <= contact_reach(i) + skin) {
      near_.push_back(i);
    } else if (use_history) {
      // out of reach until the next build: fix wall/gran would zero it at every step
      for (int j = 0; j < size_history; j++) history_one[i][j] = 0.0;
    }
  }
  near_build_ = neighbor->lastcall;
  near_valid_ = true;
}

void FixWallGranNear::post_force(int vflag)
{
  if (!near_enabled_) {
    FixWallGran::post_force(vflag);
    return;
  }
  history_update = update->setupflag ? 0 : 1;
  // at a setup, atoms may have moved, been added or reordered since the last run
  if (update->setupflag) near_valid_ = false;
  refresh_near();

  double vwall[3] = {0.0, 0.0, 0.0};
  if (wshear) vwall[axis] = vshear;
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  const bool jkr = pairstyle == GRANULAR && normal_model == JKR;
  const double rwall = 0.0;    // a plane

  for (const int i : near_) {
    double del[3] = {0.0, 0.0, 0.0};
    del[wallstyle] = signed_distance(x[i], lo, hi);
    const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
    const double reach = contact_reach(i);
    if (rsq > reach * reach) {
      if (use_history)
        for (int j = 0; j < size_history; j++) history_one[i][j] = 0.0;
      continue;
    }
    if (jkr && use_history && history_one[i][0] == 0 && rsq > radius[i] * radius[i]) {
      // within the pull-off reach but never in contact: no contact yet
      for (int j = 0; j < size_history; j++) history_one[i][j] = 0.0;
      continue;
    }
    const double meff = rmass[i];
    if (pairstyle == HOOKE)
      hooke(rsq, del[0], del[1], del[2], vwall, v[i], f[i], omega[i], torque[i], radius[i], meff,
            nullptr);
    else if (pairstyle == HOOKE_HISTORY)
      hooke_history(rsq, del[0], del[1], del[2], vwall, v[i], f[i], omega[i], torque[i],
                    radius[i], meff, history_one[i], nullptr);
    else if (pairstyle == HERTZ_HISTORY)
      hertz_history(rsq, del[0], del[1], del[2], vwall, rwall, v[i], f[i], omega[i], torque[i],
                    radius[i], meff, history_one[i], nullptr);
    else
      granular(rsq, del[0], del[1], del[2], vwall, rwall, v[i], f[i], omega[i], torque[i],
               radius[i], meff, history_one[i], nullptr);
  }
}

double FixWallGranNear::compute_scalar()
{
  double visited = 0.0;
  if (near_enabled_) {
    visited = static_cast<double>(near_.size());
  } else {
    const int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & groupbit) visited += 1.0;
  }
  double total = 0.0;
  MPI_Allreduce(&visited, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total;
}
