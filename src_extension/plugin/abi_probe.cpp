// SPDX-License-Identifier: GPL-2.0-or-later
// Configure-time ABI guard: compares the size of core LIGGGHTS classes as we
// compile them with the size libliggghts itself asks for when it creates
// them, to the byte. A mismatch means the library was built with other flags
// (e.g. SUPERQUADRIC_ACTIVE_FLAG) than the headers are compiled with here,
// which would crash at run time.
#include <mpi.h>
#include <cstdio>
#include <cstdlib>
#include <new>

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

// The guard's own test (tests/check_abi_guard.sh) sets this to pretend our
// layouts are a few bytes larger, less than malloc's 16-byte rounding.
#ifndef SOIL_ABI_SELF_TEST_EXTRA_BYTES
#define SOIL_ABI_SELF_TEST_EXTRA_BYTES 0
#endif

namespace {
// The size of every allocation made through operator new, newest last: a
// probe only runs a few commands, so this holds them all.
struct Allocation {
  const void *address;
  size_t size;
};
const size_t kMaxAllocations = 1 << 16;  // the probe makes about 1800
Allocation allocations[kMaxAllocations];
size_t allocationCount = 0;

// The latest allocation at this address (addresses are reused after delete), or 0 bytes.
size_t requestedSize(const void *object)
{
  for (size_t i = allocationCount; i > 0; i--)
    if (allocations[i - 1].address == object) return allocations[i - 1].size;
  return 0;
}

int mismatches = 0;

void check(const char *className, const void *object, size_t compiledSize)
{
  compiledSize += SOIL_ABI_SELF_TEST_EXTRA_BYTES;
  const size_t allocated = requestedSize(object);
  const bool same = allocated == compiledSize;
  std::printf("%-12s compiled %6zu bytes, library object %6zu bytes: %s\n", className,
              compiledSize, allocated, same ? "ok" : "MISMATCH");
  if (!same) mismatches++;
}
}  // namespace

// Replacing the global operator new in the executable replaces it for
// libliggghts too (ELF symbol interposition), so `new Atom(...)` inside the
// library records sizeof(Atom) as the library was compiled.
void *operator new(size_t size)
{
  void *p = std::malloc(size != 0 ? size : 1);
  if (p == nullptr) throw std::bad_alloc();
  if (allocationCount < kMaxAllocations) allocations[allocationCount++] = Allocation{p, size};
  return p;
}
void operator delete(void *p) noexcept { std::free(p); }
void operator delete(void *p, size_t) noexcept { std::free(p); }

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
  if (allocationCount == kMaxAllocations)
    std::printf("more than %zu allocations: older ones were not recorded\n", kMaxAllocations);

  delete lmp;
  MPI_Finalize();
  return mismatches == 0 ? 0 : 1;
}
