// SPDX-License-Identifier: GPL-2.0-or-later
// fix active_zone/mesh: the per-atom rest state (steps at rest, the centre where the atom froze,
// the force summed since the last check) as it moves with its atom, between ranks (exchange),
// within a rank (sorting) and into restart files. The zone itself: fix_active_zone_mesh.cpp.
#include "fix_active_zone_mesh.h"

#include <vector>

#include "atom.h"
#include "memory.h"

using namespace LAMMPS_NS;

double FixActiveZoneMesh::memory_usage()
{
  return static_cast<double>(kAtomValues) * atom->nmax * sizeof(double) +
         frozenCentres.capacity() * sizeof(double) + movingHere.capacity() + movingAll.capacity() +
         nearMoving.capacity();
}

void FixActiveZoneMesh::grow_arrays(int nmax)
{
  memory->grow(restSteps, nmax, "active_zone/mesh:restSteps");
  memory->grow(frozenAt, nmax, 3, "active_zone/mesh:frozenAt");
  memory->grow(forceSum, nmax, 3, "active_zone/mesh:forceSum");
}

void FixActiveZoneMesh::copy_arrays(int i, int j, int)
{
  restSteps[j] = restSteps[i];
  for (int d = 0; d < 3; d++) {
    frozenAt[j][d] = frozenAt[i][d];
    forceSum[j][d] = forceSum[i][d];
  }
}

void FixActiveZoneMesh::set_arrays(int i)
{
  forgetRest(i);
  for (int d = 0; d < 3; d++) frozenAt[i][d] = atom->x[i][d];
}

int FixActiveZoneMesh::pack_exchange(int i, double *buffer)
{
  buffer[0] = restSteps[i];
  for (int d = 0; d < 3; d++) {
    buffer[1 + d] = frozenAt[i][d];
    buffer[4 + d] = forceSum[i][d];
  }
  return kAtomValues;
}

int FixActiveZoneMesh::unpack_exchange(int nlocal, double *buffer)
{
  restSteps[nlocal] = buffer[0];
  for (int d = 0; d < 3; d++) {
    frozenAt[nlocal][d] = buffer[1 + d];
    forceSum[nlocal][d] = buffer[4 + d];
  }
  return kAtomValues;
}

// In restart files each atom's values follow their count (LIGGGHTS' per-atom restart layout).
int FixActiveZoneMesh::pack_restart(int i, double *buffer)
{
  buffer[0] = kAtomValues + 1;
  return pack_exchange(i, buffer + 1) + 1;
}

void FixActiveZoneMesh::unpack_restart(int nlocal, int nth)
{
  double *values = atom->extra[nlocal];
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(values[m]);
  unpack_exchange(nlocal, values + m + 1);
}

int FixActiveZoneMesh::size_restart(int)
{
  return kAtomValues + 1;
}

int FixActiveZoneMesh::maxsize_restart()
{
  return kAtomValues + 1;
}
