// SPDX-License-Identifier: GPL-2.0-or-later
// fix active_zone/mesh: keeps the particles far from a tool frozen (not
// integrated, their mutual pairs not computed) and activates them when the
// bounding box of a tool's mesh (one or several: a rig) comes within a
// distance L of them. With the rest
// keywords it is a window that travels with the tool: soil left behind that
// has come to rest, farther than L from the tool and Lw from moving soil, is
// frozen again, and wakes when the tool comes within L or moving soil within Lw.

#ifdef FIX_CLASS

FixStyle(active_zone/mesh,FixActiveZoneMesh)

#else

#ifndef SOIL_FIX_ACTIVE_ZONE_MESH_H
#define SOIL_FIX_ACTIVE_ZONE_MESH_H

#include <cstddef>
#include <string>
#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

// The fix's group is the active group (the one the integrator, gravity and
// damping act on); frozen particles leave it for frozen_group and come back.
class FixActiveZoneMesh : public Fix {
 public:
  FixActiveZoneMesh(class LAMMPS *, int, char **);
  ~FixActiveZoneMesh();
  int setmask();
  void init();
  void setup_pre_exchange();
  void post_integrate();
  void post_force(int);
  double compute_vector(int);
  double memory_usage();
  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  int pack_exchange(int, double *);
  int unpack_exchange(int, double *);
  void write_restart(FILE *);
  void restart(char *);
  int pack_restart(int, double *);
  void unpack_restart(int, int);
  int size_restart(int);
  int maxsize_restart();
  // Mask bit of the frozen particles (frozen_group).
  int frozenGroupBit() const { return frozenBit; }

 private:
  class FixMeshSurface *findMesh(const std::string &id) const;
  void readRestKeyword(const char *keyword, const char *value);
  // lo, hi of each mesh's box: 6 values per mesh.
  void toolBounds(std::vector<double> &boxes) const;
  // Within `distance` of the nearest box.
  bool withinReach(const std::vector<double> &boxes, const double *x, double distance) const;
  size_t appendFrozenCentres(const std::vector<double> &local);
  void freeze(int i);
  bool calm(int i) const;
  void forgetRest(int i);
  void printSettings() const;
  // The rest window (refreeze): the grid of cells that flags moving soil.
  void setUpGrid();
  int cellOf(const double *x) const;
  void markNearMoving();
  bool refreeze(const std::vector<double> &boxes);

  std::vector<std::string> meshIds;  // the tools' meshes (several: a rig)
  double activationDistance;  // L (m), from the particle centre to the tool's box
  int frozenBit;              // mask bit of frozen_group
  std::vector<class FixMeshSurface *> meshFixes;
  bool frozeOnce;             // the zone is set once, in the first run (kept in restart files)
  bool centresGathered;       // frozenCentres holds the frozen particles of this process's runs
  // x, y, z of every frozen particle of all ranks, the same set on each.
  std::vector<double> frozenCentres;
  size_t frozenAtStart;
  double activated;           // particles woken so far (all ranks)
  double refrozen;            // particles frozen again so far (all ranks)

  // Rest keywords: all six or none (none: frozen soil never freezes again).
  bool refreezing;
  double restSpeed;         // V (m/s): |v|^2 + (2/5) r^2 |w|^2 <= V^2, kinetic energy <= m V^2 / 2
  double restAcceleration;  // A (m/s^2): unbalanced force |f| <= m A
  double restTime;          // T (s): both held that long
  double wakeSpeed;         // U (m/s, > V): soil faster than U is moving soil, which wakes
  double wakeDistance;      // Lw (m): frozen soil within Lw of moving soil
  long checkEvery;          // steps between rest checks
  int restStepsNeeded;      // T / dt, rounded up, at the start of each run
  // Per atom: steps slower than V so far, centre when frozen (x, y, z), unbalanced force
  // summed since the last check.
  double *restSteps;
  double **frozenAt;
  double **forceSum;
  static const int kAtomValues = 7;  // per atom: restSteps, frozenAt, forceSum
  // Cells of size about Lw / 4 over the box: moving soil since the last check (this rank's, then
  // all ranks'), and the cells within Lw of a moving one.
  double gridLo[3], cellSize[3];
  int cells[3];
  std::vector<unsigned char> movingHere, movingAll;
  std::vector<unsigned char> nearMoving;
  std::vector<int> nearOffsets;  // x, y, z of the cell offsets within Lw (box to box)
};

}

#endif
#endif
