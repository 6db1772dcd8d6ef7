/* Drive LAMMPS with the cfddem styles from another program through the C library
   interface: open an instance, register the styles, run commands, read a result. */
#include "cfddem_lammps.h"
#include "library.h"

#include <mpi.h>
#include <stdio.h>

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  char *lmpargv[] = {"library_example", "-log", "none", "-screen", "none"};
  void *lmp = lammps_open(5, lmpargv, MPI_COMM_WORLD, NULL);
  int nstyles = cfddem_register(lmp);
  if (nstyles <= 0) {
    fprintf(stderr, "library_example: cfddem_register registered no style\n");
    return 1;
  }
  lammps_commands_string(lmp,
                         "units si\n"
                         "atom_style sphere\n"
                         "region box block 0 0.01 0 0.01 0 0.002\n"
                         "create_box 1 box\n"
                         "create_atoms 1 single 0.004 0.005 0.001\n"
                         "create_atoms 1 single 0.006 0.005 0.001\n"
                         "set type 1 diameter 0.002 density 2650\n");
  double natoms = lammps_get_natoms(lmp);
  printf("library_example: %d cfddem styles registered, %g atoms\n", nstyles, natoms);
  lammps_close(lmp);
  MPI_Finalize();
  return natoms == 2.0 ? 0 : 1;
}
