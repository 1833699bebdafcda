// SPDX-License-Identifier: GPL-2.0-or-later
// fix active_zone/mesh: keeps the particles far from a tool frozen (not
// integrated, their mutual pairs not computed) and activates them, once and
// for good, when the bounding box of a tool's mesh (one or several: a rig)
// comes within a distance L of them.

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
  int setmask();
  void init();
  void setup_pre_exchange();
  void post_integrate();
  double compute_vector(int);
  // Mask bit of the frozen particles (frozen_group).
  int frozenGroupBit() const { return frozenBit; }

 private:
  class FixMeshSurface *findMesh(const std::string &id) const;
  // lo, hi of each mesh's box: 6 values per mesh.
  void toolBounds(std::vector<double> &boxes) const;
  // Within `distance` of the nearest box.
  bool withinReach(const std::vector<double> &boxes, const double *x, double distance) const;
  void gatherFrozenCentres();

  std::vector<std::string> meshIds;
  double activationDistance;  // L (m), from the particle centre to the tool's box
  int frozenBit;              // mask bit of frozen_group
  std::vector<class FixMeshSurface *> meshFixes;
  bool frozeOnce;             // the zone is set once, in the first run; later runs only activate
  // x, y, z of every frozen particle of all ranks, the same list on each.
  std::vector<double> frozenCentres;
  size_t frozenAtStart;
};

}

#endif
#endif
