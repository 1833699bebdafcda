// SPDX-License-Identifier: GPL-2.0-or-later
// fix parallel_bond/critical_step: the bond kernel's critical time step of a
// bonded pair of two equal spheres of one atom type, for decks to set their time
// step from (the model checks every particle against the same formula at run time).

#ifdef FIX_CLASS

FixStyle(parallel_bond/critical_step,FixParallelBondCriticalStep)

#else

#ifndef SOIL_FIX_PARALLEL_BOND_CRITICAL_STEP_H
#define SOIL_FIX_PARALLEL_BOND_CRITICAL_STEP_H

#include "fix.h"

namespace LAMMPS_NS {

class FixParallelBondCriticalStep : public Fix {
 public:
  FixParallelBondCriticalStep(class LAMMPS *, int, char **);
  int setmask() { return 0; }  // computes once, in the constructor: nothing per step
  double compute_scalar() { return critical; }
  double compute_vector(int);

 private:
  double pairProperty(const char *name, int type) const;

  double critical;    // (s) smallest of the modes below, shear and bending combined
  double modes[4];    // (s) normal, shear, bending, twist: 1/ω of each
};

}

#endif
#endif
