// SPDX-License-Identifier: GPL-2.0-or-later
// liggghts-soil: the stock LIGGGHTS command line (-in, -var, -log, -echo,
// -screen, -partition, ...) with the soil extension's styles registered.
#include <mpi.h>

#include "input.h"
#include "lammps.h"

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  LAMMPS_NS::LAMMPS *lammps = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  lammps->input->file();
  delete lammps;
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
