// SPDX-License-Identifier: GPL-2.0-or-later
// fix damping/local: PFC-style local (non-viscous) damping of the unbalanced
// force and torque, per degree of freedom.

#ifdef FIX_CLASS

FixStyle(damping/local,FixDampingLocal)

#else

#ifndef SOIL_FIX_DAMPING_LOCAL_H
#define SOIL_FIX_DAMPING_LOCAL_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDampingLocal : public Fix {
 public:
  FixDampingLocal(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  void pre_initial_integrate();
  void pre_final_integrate();

 private:
  void dampUnbalancedLoads();

  double dampingCoefficient;  // alpha_d in [0, 1), dimensionless
  bool dampRotation;          // false when atoms carry no torque/omega
  bool setupLoadsPending;     // the forces of the run's setup are not damped yet
};

}

#endif
#endif
