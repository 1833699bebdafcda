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
    "usage: fix ID active-group active_zone/mesh mesh MESH-ID [MESH-ID ...] distance L frozen_group GROUP-ID";
bool isKeyword(const char *word)
{
  return strcmp(word, "mesh") == 0 || strcmp(word, "distance") == 0 || strcmp(word, "frozen_group") == 0;
}
}

FixActiveZoneMesh::FixActiveZoneMesh(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), activationDistance(-1.0), frozenBit(0), frozeOnce(false),
    frozenAtStart(0)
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
      // The IDs up to the next keyword: several meshes are the tools of a rig.
      const size_t given = meshIds.size();
      while (iarg + 1 < narg && !isKeyword(arg[iarg + 1])) meshIds.push_back(arg[++iarg]);
      if (meshIds.size() == given) {
        snprintf(message, sizeof(message),
                 "Illegal fix active_zone/mesh command: keyword 'mesh' without a mesh ID (%s)", kUsage);
        error->all(FLERR, message);
      }
      --iarg;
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
  const char *missing = meshIds.empty() ? "mesh" : activationDistance < 0.0 ? "distance"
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

  for (size_t m = 0; m < meshIds.size(); m++) findMesh(meshIds[m]);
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

FixMeshSurface *FixActiveZoneMesh::findMesh(const std::string &id) const
{
  FixMeshSurface *mesh =
      dynamic_cast<FixMeshSurface *>(modify->find_fix_id(id.c_str()));
  if (!mesh) {
    char message[512];
    snprintf(message, sizeof(message),
             "fix active_zone/mesh: mesh '%s' is not the ID of a fix mesh/surface (the tool)",
             id.c_str());
    error->all(FLERR, message);
  }
  return mesh;
}

void FixActiveZoneMesh::init()
{
  // Looked up every run: a mesh fix may have been replaced in between.
  meshFixes.clear();
  for (size_t m = 0; m < meshIds.size(); m++) meshFixes.push_back(findMesh(meshIds[m]));
}

void FixActiveZoneMesh::toolBounds(std::vector<double> &boxes) const
{
  // Of this step's nodes, over every rank's own triangles. (The mesh's own
  // global box takes in the origin when a rank owns no triangle.)
  const size_t meshes = meshFixes.size();
  std::vector<double> extent(6 * meshes, -std::numeric_limits<double>::max());  // -lo, hi of each
  for (size_t m = 0; m < meshes; m++) {
    TriMesh *mesh = meshFixes[m]->triMesh();
    double *e = &extent[6 * m];
    const int triangles = mesh->sizeLocal();
    for (int t = 0; t < triangles; t++)
      for (int n = 0; n < 3; n++) {
        double node[3];
        mesh->node(t, n, node);
        for (int d = 0; d < 3; d++) {
          e[d] = std::max(e[d], -node[d]);
          e[3 + d] = std::max(e[3 + d], node[d]);
        }
      }
  }
  boxes.resize(6 * meshes);
  MPI_Allreduce(&extent[0], &boxes[0], static_cast<int>(6 * meshes), MPI_DOUBLE, MPI_MAX, world);
  for (size_t k = 0; k < 6 * meshes; k += 6)
    for (int d = 0; d < 3; d++) boxes[k + d] = -boxes[k + d];
}

bool FixActiveZoneMesh::withinReach(const std::vector<double> &boxes, const double *x,
                                    double distance) const
{
  for (size_t k = 0; k < boxes.size(); k += 6) {
    const double *lo = &boxes[k], *hi = &boxes[k + 3];
    double distanceSq = 0.0;
    for (int d = 0; d < 3; d++) {
      const double outside = x[d] < lo[d] ? lo[d] - x[d] : x[d] > hi[d] ? x[d] - hi[d] : 0.0;
      distanceSq += outside * outside;
    }
    if (distanceSq < distance * distance) return true;
  }
  return false;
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
  frozenAtStart = frozenCentres.size() / 3;
}

void FixActiveZoneMesh::setup_pre_exchange()
{
  if (frozeOnce) return;
  frozeOnce = true;
  std::vector<double> boxes;
  toolBounds(boxes);
  int *mask = atom->mask;
  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || withinReach(boxes, x[i], activationDistance)) continue;
    mask[i] = (mask[i] & ~groupbit) | frozenBit;
    // A frozen particle is at rest: a velocity left from before would drag
    // the tangential springs of its contacts with active neighbours.
    for (int d = 0; d < 3; d++) v[i][d] = 0.0;
    if (omega)
      for (int d = 0; d < 3; d++) omega[i][d] = 0.0;
  }
  gatherFrozenCentres();
  if (comm->me == 0) {
    std::string meshes;
    for (size_t m = 0; m < meshIds.size(); m++) meshes += (m ? " " : "") + meshIds[m];
    char message[512];
    snprintf(message, sizeof(message),
             "active zone: %zu particles frozen beyond %g m of mesh %s\n", frozenAtStart,
             activationDistance, meshes.c_str());
    if (screen) fputs(message, screen);
    if (logfile) fputs(message, logfile);
  }
}

void FixActiveZoneMesh::post_integrate()
{
  int *mask = atom->mask;
  // Every rank holds the centres of all frozen particles, which do not move,
  // and the same boxes of the meshes: all decide alike.
  std::vector<double> boxes;
  toolBounds(boxes);
  const size_t entries = frozenCentres.size();
  bool reached = false;
  for (size_t k = 0; k < entries && !reached; k += 3)
    reached = withinReach(boxes, &frozenCentres[k], activationDistance);
  if (!reached) return;

  // Once the tool reaches one, all frozen particles within a further skin
  // wake together: the lists are rebuilt about once per skin of tool travel,
  // not in every step.
  const double batchDistance = activationDistance + neighbor->skin;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if ((mask[i] & frozenBit) && withinReach(boxes, x[i], batchDistance))
      mask[i] = (mask[i] & ~frozenBit) | groupbit;
  }
  size_t kept = 0;
  for (size_t k = 0; k < entries; k += 3) {
    if (withinReach(boxes, &frozenCentres[k], batchDistance)) continue;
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
