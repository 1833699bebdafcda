// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_damping_local.h"

#include <cmath>

#include "atom.h"
#include "error.h"
#include "force.h"
#include "soil_arguments.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixDampingLocal::FixDampingLocal(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), dampingCoefficient(0.0), dampRotation(false), setupLoadsPending(false)
{
  if (narg != 4)
    error->all(FLERR, "Illegal fix damping/local command: expected "
                      "'fix ID group-ID damping/local alpha' with 0 <= alpha < 1");
  if (!soilargs::readNumber(arg[3], dampingCoefficient))
    error->all(FLERR, "Illegal fix damping/local command: alpha must be a number in [0, 1)");
  if (!(dampingCoefficient >= 0.0 && dampingCoefficient < 1.0))
    error->all(FLERR, "Illegal fix damping/local command: alpha must be in [0, 1)");
}

int FixDampingLocal::setmask()
{
  // PRE_FINAL_INTEGRATE runs after every post_force fix (gravity, walls, ...),
  // so the damping sees the fully summed unbalanced force. PRE_INITIAL_INTEGRATE
  // damps the forces of the run's setup, which the first half kick uses.
  return PRE_INITIAL_INTEGRATE | PRE_FINAL_INTEGRATE;
}

void FixDampingLocal::init()
{
  dampRotation = atom->omega_flag && atom->torque_flag;
}

// Fixes add their setup forces in setup() in the order they were defined, so
// fixes after this one would still be missing here; before the first step's
// integration every fix has added its share.
void FixDampingLocal::setup(int)
{
  setupLoadsPending = true;
}

void FixDampingLocal::pre_initial_integrate()
{
  if (!setupLoadsPending) return;
  dampUnbalancedLoads();
  setupLoadsPending = false;
}

void FixDampingLocal::pre_final_integrate()
{
  dampUnbalancedLoads();
}

namespace {
// F_d = -alpha |F| sign(v): opposes motion, never reverses the force; 0 at rest (and for a NaN
// rate). A select, not branches: the signs of the velocities are random, and mispredicted
// branches cost more than the arithmetic.
inline double localDamping(double alpha, double load, double rate)
{
  const bool moving = (rate > 0.0) | (rate < 0.0);
  return moving ? std::copysign(alpha * std::fabs(load), -rate) : 0.0;
}
}

void FixDampingLocal::dampUnbalancedLoads()
{
  double **f = atom->f;
  double **v = atom->v;
  double **torque = atom->torque;
  double **omega = atom->omega;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double alpha = dampingCoefficient;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; d++) f[i][d] += localDamping(alpha, f[i][d], v[i][d]);
    if (dampRotation)
      for (int d = 0; d < 3; d++) torque[i][d] += localDamping(alpha, torque[i][d], omega[i][d]);
  }
}
