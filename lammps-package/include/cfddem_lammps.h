/* Public C entry points of the cfddem LAMMPS package (libcfddem_lammps.so). */
#ifndef CFDDEM_LAMMPS_H
#define CFDDEM_LAMMPS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Register every cfddem style (pair gran/jkr/bond, fix cfd/coupling, fix wall/servo,
   compute gran/bonds, ...) into a LAMMPS instance, e.g. the handle returned by
   lammps_open() or lammps_open_no_mpi(). Call it before the input uses our styles.
   Returns the number of styles registered. */
int cfddem_register(void *lmp);

/* Print the registered cfddem styles, one "kind name: info" line each, to stdout. */
void cfddem_print_styles(void);

/* Version string of the package. */
const char *cfddem_version(void);

#ifdef __cplusplus
}
#endif

#endif
