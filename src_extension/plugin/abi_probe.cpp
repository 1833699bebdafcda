// SPDX-License-Identifier: GPL-2.0-or-later
// Configure-time ABI guard: compares the size of core LIGGGHTS classes as we
// compile them with the size of the objects that libliggghts itself allocates.
// A mismatch means the library was built with other flags (e.g.
// SUPERQUADRIC_ACTIVE_FLAG) than the headers are compiled with here, which
// would crash at run time.
#include <malloc.h>
#include <mpi.h>
#include <cstdio>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "fix_wall_gran.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

namespace {
// glibc's usable size for a request of n bytes on x86_64.
size_t usableSizeFor(size_t n)
{
  size_t chunk = (n + 8 + 15) & ~static_cast<size_t>(15);
  if (chunk < 32) chunk = 32;
  return chunk - 8;
}

int mismatches = 0;

void check(const char *className, const void *object, size_t compiledSize)
{
  const size_t allocated = malloc_usable_size(const_cast<void *>(object));
  const bool same = allocated == usableSizeFor(compiledSize);
  std::printf("%-12s compiled %6zu bytes, library object %6zu usable bytes: %s\n", className,
              compiledSize, allocated, same ? "ok" : "MISMATCH");
  if (!same) mismatches++;
}
}  // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  char arg0[] = "abi_probe", log[] = "-log", none[] = "none", screen[] = "-screen";
  char *args[] = {arg0, log, none, screen, none};
  LAMMPS_NS::LAMMPS *lmp = new LAMMPS_NS::LAMMPS(5, args, MPI_COMM_WORLD);
  const char *commands[] = {
      "atom_style granular", "atom_modify map array", "boundary f f f", "newton off",
      "communicate single vel yes", "region box block 0 1 0 1 0 1 units box",
      "create_box 1 box", "pair_style gran model hooke tangential history", "pair_coeff * *",
      "fix wall all wall/gran model hooke tangential history primitive type 1 zplane 0.0"};
  for (size_t i = 0; i < sizeof(commands) / sizeof(commands[0]); i++)
    lmp->input->one(commands[i]);

  check("Atom", lmp->atom, sizeof(LAMMPS_NS::Atom));
  check("Comm", lmp->comm, sizeof(LAMMPS_NS::Comm));
  check("Domain", lmp->domain, sizeof(LAMMPS_NS::Domain));
  check("Force", lmp->force, sizeof(LAMMPS_NS::Force));
  check("Modify", lmp->modify, sizeof(LAMMPS_NS::Modify));
  check("Neighbor", lmp->neighbor, sizeof(LAMMPS_NS::Neighbor));
  check("Update", lmp->update, sizeof(LAMMPS_NS::Update));
  check("FixWallGran", lmp->modify->fix[lmp->modify->find_fix("wall")],
        sizeof(LAMMPS_NS::FixWallGran));

  delete lmp;
  MPI_Finalize();
  return mismatches == 0 ? 0 : 1;
}
