/* Drive LAMMPS with the cfddem styles from another program through the C library
   interface: open an instance, register the styles, run commands, read results.

   Two touching 2 mm spheres (E = 1 MPa, surface energy 1 J/m^2) are bonded with
   pair gran/jkr/bond and pulled apart at a relative speed V (m/s). A slow pull stays
   bound by the JKR adhesion (the bond holds); a fast one carries far more kinetic energy
   than the bond's work of separation and breaks it. In both cases the pair forces are
   equal and opposite, so the total momentum stays zero. Exit status 0 when all holds. */
#include "cfddem_lammps.h"

#include <math.h>
#include <mpi.h>

/* library.h declares lammps_open() (which takes an MPI communicator) only when asked. */
#define LAMMPS_LIB_MPI 1
#include "library.h"
#include <stdio.h>

/* Runs one pull at relative speed v (m/s); returns the numbers of intact and broken bonds
   and the total x momentum (kg m/s) and |f1 + f2| (N) at the end, or -1 on failure. */
static int pull_apart(double v, double *intact, double *broken, double *momentum,
                      double *fsum, double *separation)
{
  char *lmpargv[] = {"library_example", "-log", "none", "-screen", "none"};
  void *lmp = lammps_open(5, lmpargv, MPI_COMM_WORLD, NULL);
  if (cfddem_register(lmp) <= 0) {
    fprintf(stderr, "library_example: cfddem_register registered no style\n");
    return -1;
  }
  char pull[256];
  snprintf(pull, sizeof(pull),
           "velocity all set 0 0 0\n"
           "set atom 1 vx %.17g\n"
           "set atom 2 vx %.17g\n",
           -0.5 * v, 0.5 * v);
  lammps_commands_string(lmp,
                         "units si\n"
                         "atom_style sphere\n"
                         "atom_modify map array\n"
                         "boundary f f f\n"
                         "comm_modify vel yes\n"
                         "region box block 0 0.01 0 0.01 0 0.002\n"
                         "create_box 1 box\n"
                         "create_atoms 1 single 0.00400 0.005 0.001\n"
                         "create_atoms 1 single 0.00599 0.005 0.001\n"
                         "set type 1 diameter 0.002\n"
                         "set type 1 density 2650\n"
                         "pair_style gran/jkr/bond\n"
                         "pair_coeff * * jkr 1e6 0 0.3 1.0 damping viscoelastic "
                         "tangential mindlin NULL 1.0 0.5\n"
                         "compute bonds all gran/bonds\n"
                         "fix integrate all nve/sphere\n"
                         "timestep 1e-6\n"
                         "pair_modify bond/form yes\n"
                         "run 0\n");
  lammps_commands_string(lmp, pull);
  lammps_command(lmp, "run 400");

  double *bonds = (double *) lammps_extract_compute(lmp, "bonds", LMP_STYLE_GLOBAL,
                                                    LMP_TYPE_VECTOR);
  double x[6], vel[6], f[6];
  lammps_gather_atoms(lmp, "x", 1, 3, x);
  lammps_gather_atoms(lmp, "v", 1, 3, vel);
  lammps_gather_atoms(lmp, "f", 1, 3, f);
  if (!bonds) {
    fprintf(stderr, "library_example: compute gran/bonds gave no vector\n");
    return -1;
  }
  *intact = bonds[0];
  *broken = bonds[1];
  /* Equal masses: momentum is m (v1 + v2); report v1 + v2 times the mass. */
  const double mass = 2650.0 * 4.0 / 3.0 * M_PI * 1e-9;
  *momentum = mass * (vel[0] + vel[3]);
  *fsum = fabs(f[0] + f[3]);
  *separation = x[3] - x[0];
  lammps_close(lmp);
  return 0;
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int failures = 0;
  const double speeds[2] = {0.01, 2.0};    /* m/s: slow (holds), fast (breaks) */
  for (int k = 0; k < 2; ++k) {
    double intact, broken, momentum, fsum, separation;
    if (pull_apart(speeds[k], &intact, &broken, &momentum, &fsum, &separation) != 0) {
      ++failures;
      continue;
    }
    printf("library_example: pull at %g m/s: %g intact, %g broken bonds, centre distance "
           "%.6g m, momentum %.3g kg m/s, |f1+f2| %.3g N\n",
           speeds[k], intact, broken, separation, momentum, fsum);
    const int expect_broken = k == 1;
    if (intact != (expect_broken ? 0.0 : 1.0) || broken != (expect_broken ? 1.0 : 0.0)) {
      fprintf(stderr, "library_example: expected the bond to %s at %g m/s\n",
              expect_broken ? "break" : "hold", speeds[k]);
      ++failures;
    }
    /* Bound: the centres stay within contact range; broken: they fly apart. */
    if (expect_broken ? separation < 0.0025 : separation > 0.00201) {
      fprintf(stderr, "library_example: centre distance %g m is not what a %s bond gives\n",
              separation, expect_broken ? "broken" : "holding");
      ++failures;
    }
    if (fabs(momentum) > 1e-18 || fsum > 1e-12) {
      fprintf(stderr, "library_example: momentum or force balance violated\n");
      ++failures;
    }
  }
  MPI_Finalize();
  return failures == 0 ? 0 : 1;
}
