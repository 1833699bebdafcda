// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_active_zone_mesh.h"

#include <mpi.h>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_mesh_surface.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "soil_arguments.h"
#include "tri_mesh.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const char *const kUsage =
    "usage: fix ID active-group active_zone/mesh mesh MESH-ID [MESH-ID ...] distance L frozen_group GROUP-ID "
    "[rest_speed V rest_acceleration A rest_time T wake_speed U wake_distance Lw every N]";
bool isKeyword(const char *word)
{
  const char *const keywords[] = {"mesh", "distance", "frozen_group", "rest_speed", "rest_acceleration",
                                  "rest_time", "wake_speed", "wake_distance", "every"};
  for (size_t k = 0; k < sizeof(keywords) / sizeof(keywords[0]); k++)
    if (strcmp(word, keywords[k]) == 0) return true;
  return false;
}
}

FixActiveZoneMesh::FixActiveZoneMesh(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), activationDistance(-1.0), frozenBit(0),
    frozeOnce(false), centresGathered(false), frozenAtStart(0), activated(0.0), refrozen(0.0), refreezing(false),
    restSpeed(-1.0), restAcceleration(-1.0), restTime(-1.0), wakeSpeed(-1.0), wakeDistance(-1.0), checkEvery(0), restStepsNeeded(1),
    restSteps(NULL), frozenAt(NULL), forceSum(NULL)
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
      readRestKeyword(arg[iarg], arg[iarg + 1]);
    }
  }
  const char *missing = meshIds.empty() ? "mesh" : activationDistance < 0.0 ? "distance"
                        : !frozenName ? "frozen_group" : NULL;
  if (missing) {
    snprintf(message, sizeof(message),
             "Illegal fix active_zone/mesh command: missing keyword '%s' (%s)", missing, kUsage);
    error->all(FLERR, message);
  }
  const bool restGiven[6] = {restSpeed >= 0.0, restAcceleration >= 0.0, restTime >= 0.0,
                             wakeSpeed >= 0.0, wakeDistance >= 0.0, checkEvery > 0};
  const char *restNames[6] = {"rest_speed", "rest_acceleration", "rest_time", "wake_speed",
                              "wake_distance", "every"};
  for (int k = 0; k < 6; k++) refreezing = refreezing || restGiven[k];
  for (int k = 0; k < 6 && refreezing; k++)
    if (!restGiven[k]) {
      snprintf(message, sizeof(message),
               "Illegal fix active_zone/mesh command: missing keyword '%s' (rest_speed, "
               "rest_acceleration, rest_time, wake_speed, wake_distance and every go together: %s)", restNames[k], kUsage);
      error->all(FLERR, message);
    }
  if (refreezing && !(wakeSpeed > restSpeed)) {
    snprintf(message, sizeof(message),
             "Illegal fix active_zone/mesh command: wake_speed = %g m/s is outside its valid range "
             "(> rest_speed = %g m/s)", wakeSpeed, restSpeed);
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
  size_vector = 5;
  global_freq = 1;
  extvector = 0;
  create_attribute = 1;
  // The zone's state and the atoms' rest state go into restart files (a resumed cut goes on).
  restart_global = 1;
  restart_peratom = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
}

FixActiveZoneMesh::~FixActiveZoneMesh()
{
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(restSteps);
  memory->destroy(frozenAt);
  memory->destroy(forceSum);
}

void FixActiveZoneMesh::readRestKeyword(const char *keyword, const char *value)
{
  char message[512];
  if (strcmp(keyword, "every") == 0) {
    if (!soilargs::readInteger(value, 1, 1000000000L, checkEvery)) {
      snprintf(message, sizeof(message),
               "Illegal fix active_zone/mesh command: every = %s is outside its valid range (an "
               "integer number of steps >= 1 between rest checks)", value);
      error->all(FLERR, message);
    }
    return;
  }
  double *target = strcmp(keyword, "rest_speed") == 0 ? &restSpeed
                   : strcmp(keyword, "rest_acceleration") == 0 ? &restAcceleration
                   : strcmp(keyword, "rest_time") == 0 ? &restTime
                   : strcmp(keyword, "wake_speed") == 0 ? &wakeSpeed
                   : strcmp(keyword, "wake_distance") == 0 ? &wakeDistance : NULL;
  const char *range = target == &restSpeed ? "a speed V > 0 in m/s"
                      : target == &wakeSpeed ? "a speed U > rest_speed in m/s"
                      : target == &wakeDistance ? "a length > 0 in m, from moving soil"
                      : target == &restAcceleration ? "an acceleration A > 0 in m/s^2"
                                                    : "a time T > 0 in s";
  if (!target) {
    snprintf(message, sizeof(message),
             "Illegal fix active_zone/mesh command: unknown keyword '%s' (valid: mesh, distance, "
             "frozen_group, rest_speed, rest_acceleration, rest_time, wake_speed, wake_distance, every; %s)", keyword, kUsage);
    error->all(FLERR, message);
  }
  if (!soilargs::readNumber(value, *target) || !(*target > 0.0)) {
    snprintf(message, sizeof(message),
             "Illegal fix active_zone/mesh command: %s = %s is outside its valid range (%s)", keyword,
             value, range);
    error->all(FLERR, message);
  }
}

int FixActiveZoneMesh::setmask()
{
  // PRE_EXCHANGE only for setup_pre_exchange: the zone is set before the
  // first neighbour build of the run, so frozen pairs are never listed.
  // POST_FORCE: the rest test sees the unbalanced force before local damping
  // (pre_final_integrate) alters it.
  return PRE_EXCHANGE | POST_INTEGRATE | (refreezing ? POST_FORCE : 0);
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
  if (!refreezing) return;
  if (!atom->radius || !atom->rmass || !atom->omega)
    error->all(FLERR, "fix active_zone/mesh: rest_speed, rest_acceleration and rest_time need "
                      "spheres with radius, mass and angular velocity (atom_style granular)");
  restStepsNeeded = std::max(1, static_cast<int>(std::ceil(restTime / update->dt)));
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

// Appends the centres of this rank's newly frozen atoms, and every other rank's, to the set all
// ranks hold (in rank order; the set's order does not matter). Returns how many were added.
size_t FixActiveZoneMesh::appendFrozenCentres(const std::vector<double> &local)
{
  const int count = static_cast<int>(local.size());
  std::vector<int> counts(comm->nprocs), offsets(comm->nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, &counts[0], 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
  const size_t added = static_cast<size_t>(offsets[comm->nprocs - 1]) + counts[comm->nprocs - 1];
  if (added == 0) return 0;
  std::vector<double> all(added);
  MPI_Allgatherv(local.empty() ? NULL : &local[0], count, MPI_DOUBLE, &all[0], &counts[0],
                 &offsets[0], MPI_DOUBLE, world);
  frozenCentres.insert(frozenCentres.end(), all.begin(), all.end());
  return added / 3;
}

void FixActiveZoneMesh::freeze(int i)
{
  atom->mask[i] = (atom->mask[i] & ~groupbit) | frozenBit;
  // A frozen particle is at rest: a velocity left from before would drag
  // the tangential springs of its contacts with active neighbours.
  for (int d = 0; d < 3; d++) {
    atom->v[i][d] = 0.0;
    if (atom->omega) atom->omega[i][d] = 0.0;
    frozenAt[i][d] = atom->x[i][d];
  }
  forgetRest(i);
}

void FixActiveZoneMesh::forgetRest(int i)
{
  restSteps[i] = 0.0;
  for (int d = 0; d < 3; d++) forceSum[i][d] = 0.0;
}

void FixActiveZoneMesh::setup_pre_exchange()
{
  if (refreezing) setUpGrid();
  if (centresGathered) return;
  centresGathered = true;
  // Continued from a restart file (frozeOnce restored): the zone is in the masks and the atoms'
  // rest state already; only the centres are gathered again.
  const bool setZone = !frozeOnce;
  std::vector<double> boxes;
  toolBounds(boxes);
  const int *mask = atom->mask;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  std::vector<double> local;
  for (int i = 0; i < nlocal; i++) {
    if (setZone) {
      set_arrays(i);
      if ((mask[i] & groupbit) && !withinReach(boxes, x[i], activationDistance)) freeze(i);
    }
    // Also the atoms a restart file left in frozen_group.
    if (mask[i] & frozenBit) local.insert(local.end(), x[i], x[i] + 3);
  }
  const size_t frozen = appendFrozenCentres(local);
  if (setZone) {
    frozeOnce = true;
    frozenAtStart = frozen;
  }
  if (comm->me == 0) printSettings();
}

// Restart record: whether the zone was set, how many it froze then, woke and froze again since.
void FixActiveZoneMesh::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double state[4] = {frozeOnce ? 1.0 : 0.0, static_cast<double>(frozenAtStart), activated, refrozen};
  const int size = sizeof(state);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(state, sizeof(double), 4, fp);
}

void FixActiveZoneMesh::restart(char *buffer)
{
  const double *state = reinterpret_cast<const double *>(buffer);
  frozeOnce = state[0] != 0.0;
  frozenAtStart = static_cast<size_t>(state[1]);
  activated = state[2];
  refrozen = state[3];
}

void FixActiveZoneMesh::printSettings() const
{
  std::string meshes;
  for (size_t m = 0; m < meshIds.size(); m++) meshes += (m ? " " : "") + meshIds[m];
  const char *meshId = meshes.c_str();
  char message[1024];
  int length = snprintf(message, sizeof(message),
                        "active zone: %zu particles frozen beyond %g m of mesh %s\n", frozenAtStart,
                        activationDistance, meshId);
  if (refreezing)
    // The bond bound: the contact points of two resting spheres move at most
    // sqrt(1 + 5/2) V each (Cauchy-Schwarz on v^2 + (2/5) r^2 w^2 <= V^2).
    snprintf(message + length, sizeof(message) - length,
             "active zone: refreeze at rest for rest_time %g s (%d steps): speed <= rest_speed %g m/s "
             "(kinetic energy <= m V^2 / 2), unbalanced force <= m x rest_acceleration %g m/s^2, "
             "bond ends' relative travel <= 2 sqrt(3.5) V T = %g m; farther than L + skin = %g m "
             "from mesh %s and than wake_distance %g m from soil faster than wake_speed %g m/s; "
             "checked every %ld steps\n",
             restTime, restStepsNeeded, restSpeed, restAcceleration,
             2.0 * std::sqrt(3.5) * restSpeed * restTime, activationDistance + neighbor->skin,
             meshId, wakeDistance, wakeSpeed, checkEvery);
  if (screen) fputs(message, screen);
  if (logfile) fputs(message, logfile);
}

void FixActiveZoneMesh::post_integrate()
{
  int *mask = atom->mask;
  // Every rank holds the centres of all frozen particles, which do not move,
  // and the same box of the mesh: all decide alike.
  std::vector<double> boxes;
  toolBounds(boxes);
  const size_t entries = frozenCentres.size();
  bool reached = false;
  for (size_t k = 0; k < entries && !reached; k += 3)
    reached = withinReach(boxes, &frozenCentres[k], activationDistance);
  bool changed = false;
  if (reached) {
    // Once the tool reaches one, all frozen particles within a further skin
    // wake together: the lists are rebuilt about once per skin of tool travel,
    // not in every step.
    const double batchDistance = activationDistance + neighbor->skin;
    double **x = atom->x;
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & frozenBit) && withinReach(boxes, x[i], batchDistance)) {
        mask[i] = (mask[i] & ~frozenBit) | groupbit;
        forgetRest(i);
      }
    size_t kept = 0;
    for (size_t k = 0; k < entries; k += 3) {
      if (withinReach(boxes, &frozenCentres[k], batchDistance)) continue;
      for (int d = 0; d < 3; d++) frozenCentres[kept + d] = frozenCentres[k + d];
      kept += 3;
    }
    activated += (entries - kept) / 3;
    frozenCentres.resize(kept);
    changed = true;
  }
  if (refreezing && update->ntimestep % checkEvery == 0) changed = refreeze(boxes) || changed;

  // Rebuilt in this step (decide() follows post_integrate): the new pairs
  // and bonds are computed at once, and borders carry the new masks to the
  // ghosts. The decision is the same on every rank.
  if (changed) next_reneighbor = update->ntimestep;
}

void FixActiveZoneMesh::post_force(int)
{
  // After gravity and the walls (fixes defined earlier), before local damping: f is the
  // unbalanced force. Its mean over the check interval is tested, not each step's value, which
  // swings with the contacts' vibration at speeds far below V.
  const int *mask = atom->mask;
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **x = atom->x;
  const double *radius = atom->radius;
  const double restSq = restSpeed * restSpeed, wakeSq = wakeSpeed * wakeSpeed;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double spin = 0.4 * radius[i] * radius[i];
    double kinetic = 0.0;
    for (int d = 0; d < 3; d++) kinetic += v[i][d] * v[i][d] + spin * omega[i][d] * omega[i][d];
    if (kinetic > wakeSq) movingHere[cellOf(x[i])] = 1;
    if (kinetic > restSq) {
      forgetRest(i);
      continue;
    }
    restSteps[i] += 1.0;
    for (int d = 0; d < 3; d++) forceSum[i][d] += f[i][d];
  }
}

void FixActiveZoneMesh::setUpGrid()
{
  // Cells of about Lw / 4 (at most about 10^5 of them, larger cells only widen the margin): a
  // cell is near moving soil if its box is within Lw of a cell with moving soil in it.
  const double *lo = domain->boxlo, *hi = domain->boxhi;
  const double volume = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  const double size = std::max(0.25 * wakeDistance, std::cbrt(volume / 1.0e5));
  size_t total = 1;
  for (int d = 0; d < 3; d++) {
    cells[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) / size)));
    gridLo[d] = lo[d];
    cellSize[d] = (hi[d] - lo[d]) / cells[d];
    total *= cells[d];
  }
  movingHere.assign(total, 0);
  movingAll.assign(total, 0);
  nearMoving.assign(total, 0);
  // The cell offsets whose box is within Lw of a cell's box.
  nearOffsets.clear();
  int reach[3];
  for (int d = 0; d < 3; d++) reach[d] = static_cast<int>(std::ceil(wakeDistance / cellSize[d])) + 1;
  const double limitSq = wakeDistance * wakeDistance;
  for (int z = -reach[2]; z <= reach[2]; z++)
    for (int y = -reach[1]; y <= reach[1]; y++)
      for (int x = -reach[0]; x <= reach[0]; x++) {
        const int offset[3] = {x, y, z};
        double gapSq = 0.0;
        for (int d = 0; d < 3; d++) {
          const double gap = std::max(0, std::abs(offset[d]) - 1) * cellSize[d];
          gapSq += gap * gap;
        }
        if (gapSq < limitSq) nearOffsets.insert(nearOffsets.end(), offset, offset + 3);
      }
}

int FixActiveZoneMesh::cellOf(const double *x) const
{
  int index[3];
  for (int d = 0; d < 3; d++) {
    const int c = static_cast<int>(std::floor((x[d] - gridLo[d]) / cellSize[d]));
    index[d] = std::min(std::max(c, 0), cells[d] - 1);
  }
  return (index[2] * cells[1] + index[1]) * cells[0] + index[0];
}

void FixActiveZoneMesh::markNearMoving()
{
  std::fill(nearMoving.begin(), nearMoving.end(), 0);
  const size_t offsets = nearOffsets.size();
  for (int cz = 0; cz < cells[2]; cz++)
    for (int cy = 0; cy < cells[1]; cy++)
      for (int cx = 0; cx < cells[0]; cx++) {
        if (!movingAll[(cz * cells[1] + cy) * cells[0] + cx]) continue;
        for (size_t k = 0; k < offsets; k += 3) {
          const int x = cx + nearOffsets[k], y = cy + nearOffsets[k + 1], z = cz + nearOffsets[k + 2];
          if (x < 0 || y < 0 || z < 0 || x >= cells[0] || y >= cells[1] || z >= cells[2]) continue;
          nearMoving[(z * cells[1] + y) * cells[0] + x] = 1;
        }
      }
}

// Every check: frozen soil near moving soil wakes; active soil at rest for T, farther than L +
// skin from the tool and than Lw from moving soil, freezes. Moving soil is known from the integer
// flags of all ranks (a maximum, independent of order), frozen centres from the shared set.
bool FixActiveZoneMesh::refreeze(const std::vector<double> &boxes)
{
  MPI_Allreduce(&movingHere[0], &movingAll[0], static_cast<int>(movingHere.size()),
                MPI_UNSIGNED_CHAR, MPI_MAX, world);
  std::fill(movingHere.begin(), movingHere.end(), 0);
  markNearMoving();

  int *mask = atom->mask;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  const double freezeDistance = activationDistance + neighbor->skin;
  std::vector<double> local;
  for (int i = 0; i < nlocal; i++) {
    const bool near = nearMoving[cellOf(x[i])] != 0;
    if ((mask[i] & frozenBit) && near) {
      mask[i] = (mask[i] & ~frozenBit) | groupbit;
      forgetRest(i);
    } else if ((mask[i] & groupbit) && !near && restSteps[i] >= restStepsNeeded &&
               calm(i) && !withinReach(boxes, x[i], freezeDistance)) {
      freeze(i);
      local.insert(local.end(), x[i], x[i] + 3);
    }
    for (int d = 0; d < 3; d++) forceSum[i][d] = 0.0;
  }
  const size_t entries = frozenCentres.size();
  size_t kept = 0;
  for (size_t k = 0; k < entries; k += 3) {
    if (nearMoving[cellOf(&frozenCentres[k])]) continue;
    for (int d = 0; d < 3; d++) frozenCentres[kept + d] = frozenCentres[k + d];
    kept += 3;
  }
  frozenCentres.resize(kept);
  const size_t woken = (entries - kept) / 3;
  const size_t added = appendFrozenCentres(local);
  activated += woken;
  refrozen += added;
  return woken + added > 0;
}

// The mean unbalanced force since the last check (or since the atom slowed below V) <= m A.
bool FixActiveZoneMesh::calm(int i) const
{
  const double steps = std::min(restSteps[i], static_cast<double>(checkEvery));
  double sq = 0.0;
  for (int d = 0; d < 3; d++) sq += forceSum[i][d] * forceSum[i][d];
  const double limit = steps * atom->rmass[i] * restAcceleration;
  return sq <= limit * limit;
}

double FixActiveZoneMesh::compute_vector(int n)
{
  const double frozen = frozenCentres.size() / 3;
  if (n == 0) return frozen;
  if (n == 1) return activated;
  if (n == 2) return refrozen;
  if (n == 3) return atom->natoms > 0 ? frozen / atom->natoms : 0.0;
  // The largest displacement of a frozen atom since it froze: exactly 0 unless something moved it.
  double largest = 0.0;
  const int *mask = atom->mask;
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & frozenBit)) continue;
    double sq = 0.0;
    for (int d = 0; d < 3; d++) sq += (x[i][d] - frozenAt[i][d]) * (x[i][d] - frozenAt[i][d]);
    largest = std::max(largest, std::sqrt(sq));
  }
  double global = 0.0;
  MPI_Allreduce(&largest, &global, 1, MPI_DOUBLE, MPI_MAX, world);
  return global;
}
