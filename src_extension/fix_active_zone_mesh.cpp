// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_active_zone_mesh.h"

#include <mpi.h>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_mesh_surface.h"
#include "group.h"
#include "modify.h"
#include "neighbor.h"
#include "soil_arguments.h"
#include "tri_mesh.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const char *const kUsage =
    "usage: fix ID active-group active_zone/mesh mesh MESH-ID distance L frozen_group GROUP-ID";
}

FixActiveZoneMesh::FixActiveZoneMesh(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), activationDistance(-1.0), frozenBit(0), meshFix(NULL),
    frozeOnce(false), centresGathered(false), frozenAtStart(0)
{
  char message[512];
  const char *frozenName = NULL;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) {
      snprintf(message, sizeof(message),
               "Illegal fix active_zone/mesh command: keyword '%s' without value (%s)", arg[iarg],
               kUsage);
      error->all(FLERR, message);
    }
    if (strcmp(arg[iarg], "mesh") == 0) {
      meshId = arg[iarg + 1];
    } else if (strcmp(arg[iarg], "distance") == 0) {
      if (!soilargs::readNumber(arg[iarg + 1], activationDistance) || !(activationDistance > 0.0)) {
        snprintf(message, sizeof(message),
                 "Illegal fix active_zone/mesh command: distance = %s is outside its valid range "
                 "(a length L > 0 in m, from the particle centre to the tool's bounding box)",
                 arg[iarg + 1]);
        error->all(FLERR, message);
      }
    } else if (strcmp(arg[iarg], "frozen_group") == 0) {
      frozenName = arg[iarg + 1];
    } else {
      snprintf(message, sizeof(message),
               "Illegal fix active_zone/mesh command: unknown keyword '%s' (valid: mesh, distance, "
               "frozen_group; %s)", arg[iarg], kUsage);
      error->all(FLERR, message);
    }
  }
  const char *missing = meshId.empty() ? "mesh" : activationDistance < 0.0 ? "distance"
                        : !frozenName ? "frozen_group" : NULL;
  if (missing) {
    snprintf(message, sizeof(message),
             "Illegal fix active_zone/mesh command: missing keyword '%s' (%s)", missing, kUsage);
    error->all(FLERR, message);
  }

  const int frozenGroup = group->find(frozenName);
  if (frozenGroup < 0 || frozenGroup == igroup || frozenGroup == 0) {
    snprintf(message, sizeof(message),
             "Illegal fix active_zone/mesh command: frozen_group '%s' must be an existing group "
             "other than 'all' and the fix's own (create it empty with 'group %s initialize')",
             frozenName, frozenName);
    error->all(FLERR, message);
  }
  frozenBit = group->bitmask[frozenGroup];

  findMesh();
  restart_global = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 0;
}

int FixActiveZoneMesh::setmask()
{
  // PRE_EXCHANGE only for setup_pre_exchange: the zone is set before the
  // first neighbour build of the run, so frozen pairs are never listed.
  return PRE_EXCHANGE | POST_INTEGRATE;
}

FixMeshSurface *FixActiveZoneMesh::findMesh() const
{
  FixMeshSurface *mesh =
      dynamic_cast<FixMeshSurface *>(modify->find_fix_id(meshId.c_str()));
  if (!mesh) {
    char message[512];
    snprintf(message, sizeof(message),
             "fix active_zone/mesh: mesh '%s' is not the ID of a fix mesh/surface (the tool)",
             meshId.c_str());
    error->all(FLERR, message);
  }
  return mesh;
}

void FixActiveZoneMesh::init()
{
  // Looked up every run: the mesh fix may have been replaced in between.
  meshFix = findMesh();
}

void FixActiveZoneMesh::toolBounds(double *lo, double *hi) const
{
  // Of this step's nodes, over every rank's own triangles. (The mesh's own
  // global box takes in the origin when a rank owns no triangle.)
  TriMesh *mesh = meshFix->triMesh();
  double extent[6];  // -lo, hi: one maximum reduction for both
  for (int d = 0; d < 6; d++) extent[d] = -std::numeric_limits<double>::max();
  const int triangles = mesh->sizeLocal();
  for (int t = 0; t < triangles; t++)
    for (int n = 0; n < 3; n++) {
      double node[3];
      mesh->node(t, n, node);
      for (int d = 0; d < 3; d++) {
        extent[d] = std::max(extent[d], -node[d]);
        extent[3 + d] = std::max(extent[3 + d], node[d]);
      }
    }
  double global[6];
  MPI_Allreduce(extent, global, 6, MPI_DOUBLE, MPI_MAX, world);
  for (int d = 0; d < 3; d++) {
    lo[d] = -global[d];
    hi[d] = global[3 + d];
  }
}

bool FixActiveZoneMesh::withinReach(const double *lo, const double *hi, const double *x,
                                    double distance) const
{
  double distanceSq = 0.0;
  for (int d = 0; d < 3; d++) {
    const double outside = x[d] < lo[d] ? lo[d] - x[d] : x[d] > hi[d] ? x[d] - hi[d] : 0.0;
    distanceSq += outside * outside;
  }
  return distanceSq < distance * distance;
}

void FixActiveZoneMesh::gatherFrozenCentres()
{
  std::vector<double> local;
  const int *mask = atom->mask;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & frozenBit) local.insert(local.end(), x[i], x[i] + 3);
  const int count = static_cast<int>(local.size());
  std::vector<int> counts(comm->nprocs), offsets(comm->nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, &counts[0], 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
  frozenCentres.resize(offsets[comm->nprocs - 1] + counts[comm->nprocs - 1]);
  MPI_Allgatherv(local.empty() ? NULL : &local[0], count, MPI_DOUBLE,
                 frozenCentres.empty() ? NULL : &frozenCentres[0], &counts[0], &offsets[0],
                 MPI_DOUBLE, world);
  centresGathered = true;
}

void FixActiveZoneMesh::setup_pre_exchange()
{
  if (centresGathered) return;
  // Continued from a restart file: the zone is in the group masks already.
  if (!frozeOnce) freezeBeyondReach();
  gatherFrozenCentres();
}

void FixActiveZoneMesh::freezeBeyondReach()
{
  frozeOnce = true;
  double lo[3], hi[3];
  toolBounds(lo, hi);
  int *mask = atom->mask;
  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || withinReach(lo, hi, x[i], activationDistance)) continue;
    mask[i] = (mask[i] & ~groupbit) | frozenBit;
    // A frozen particle is at rest: a velocity left from before would drag
    // the tangential springs of its contacts with active neighbours.
    for (int d = 0; d < 3; d++) v[i][d] = 0.0;
    if (omega)
      for (int d = 0; d < 3; d++) omega[i][d] = 0.0;
  }
  bigint local = 0, total = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & frozenBit) local++;
  MPI_Allreduce(&local, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  frozenAtStart = total;
  if (comm->me == 0) {
    char message[256];
    snprintf(message, sizeof(message),
             "active zone: %zu particles frozen beyond %g m of mesh %s\n", frozenAtStart,
             activationDistance, meshId.c_str());
    if (screen) fputs(message, screen);
    if (logfile) fputs(message, logfile);
  }
}

// The zone's state: whether it was set, and how many it froze then (f_ID[2] counts on).
void FixActiveZoneMesh::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double state[2] = {frozeOnce ? 1.0 : 0.0, static_cast<double>(frozenAtStart)};
  const int size = sizeof(state);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(state, sizeof(double), 2, fp);
}

void FixActiveZoneMesh::restart(char *buffer)
{
  const double *state = reinterpret_cast<const double *>(buffer);
  frozeOnce = state[0] != 0.0;
  frozenAtStart = static_cast<size_t>(state[1]);
}

void FixActiveZoneMesh::post_integrate()
{
  int *mask = atom->mask;
  // Every rank holds the centres of all frozen particles, which do not move,
  // and the same box of the mesh: all decide alike.
  double lo[3], hi[3];
  toolBounds(lo, hi);
  const size_t entries = frozenCentres.size();
  bool reached = false;
  for (size_t k = 0; k < entries && !reached; k += 3)
    reached = withinReach(lo, hi, &frozenCentres[k], activationDistance);
  if (!reached) return;

  // Once the tool reaches one, all frozen particles within a further skin
  // wake together: the lists are rebuilt about once per skin of tool travel,
  // not in every step.
  const double batchDistance = activationDistance + neighbor->skin;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if ((mask[i] & frozenBit) && withinReach(lo, hi, x[i], batchDistance))
      mask[i] = (mask[i] & ~frozenBit) | groupbit;
  }
  size_t kept = 0;
  for (size_t k = 0; k < entries; k += 3) {
    if (withinReach(lo, hi, &frozenCentres[k], batchDistance)) continue;
    for (int d = 0; d < 3; d++) frozenCentres[kept + d] = frozenCentres[k + d];
    kept += 3;
  }
  frozenCentres.resize(kept);

  // Rebuilt in this step (decide() follows post_integrate): the new pairs
  // and bonds are computed at once, and borders carry the new masks to the ghosts.
  next_reneighbor = update->ntimestep;
}

double FixActiveZoneMesh::compute_vector(int n)
{
  const double frozen = frozenCentres.size() / 3;
  return n == 0 ? frozen : frozenAtStart - frozen;
}
