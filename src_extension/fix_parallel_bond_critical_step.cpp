// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_parallel_bond_critical_step.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_global.h"
#include "math_const.h"
#include "modify.h"
#include "parallel_bond_critical_step.h"
#include "soil_arguments.h"

using namespace LAMMPS_NS;

namespace {
const char *const kUsage =
    "usage: fix ID all parallel_bond/critical_step radius R density RHO [type T]";

// A positive finite number, or an error naming the keyword and its range.
double positiveValue(Error *error, const char *keyword, const char *text)
{
  double value = 0.0;
  if (!soilargs::readNumber(text, value) || !(value > 0.0)) {
    char message[256];
    snprintf(message, sizeof(message),
             "fix parallel_bond/critical_step: %s must be a number > 0, got '%s' (%s)", keyword,
             text, kUsage);
    error->all(FLERR, message);
  }
  return value;
}
}

FixParallelBondCriticalStep::FixParallelBondCriticalStep(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), critical(0.0)
{
  double radius = -1.0, density = -1.0;
  int type = 1;
  char message[256];
  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) {
      snprintf(message, sizeof(message),
               "fix parallel_bond/critical_step: keyword '%s' without value (%s)", arg[iarg], kUsage);
      error->all(FLERR, message);
    }
    if (strcmp(arg[iarg], "radius") == 0) {
      radius = positiveValue(error, "radius (m)", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "density") == 0) {
      density = positiveValue(error, "density (kg/m^3)", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "type") == 0) {
      long value = 0;
      if (!soilargs::readInteger(arg[iarg + 1], 1, atom->ntypes, value)) {
        snprintf(message, sizeof(message),
                 "fix parallel_bond/critical_step: type must be an atom type in 1..%d, got '%s'",
                 atom->ntypes, arg[iarg + 1]);
        error->all(FLERR, message);
      }
      type = static_cast<int>(value);
    } else {
      snprintf(message, sizeof(message), "fix parallel_bond/critical_step: unknown keyword '%s' (%s)",
               arg[iarg], kUsage);
      error->all(FLERR, message);
    }
  }
  if (radius < 0.0 || density < 0.0)
    error->all(FLERR, "fix parallel_bond/critical_step: radius and density are required");

  const double mass = density * 4.0 / 3.0 * MathConst::MY_PI * radius * radius * radius;
  const double inertia = 0.4 * mass * radius * radius;
  const soilbond::BondedPairInertia twin = {mass, mass, inertia, inertia, radius, radius};
  soilbond::BondParameters bond = soilbond::BondParameters();
  bond.bondRadiusMultiplier = pairProperty("bondRadiusMultiplier", type);
  bond.bondNormalStiffness = pairProperty("bondNormalStiffness", type);
  bond.bondShearStiffness = pairProperty("bondShearStiffness", type);
  const soilbond::BondTimeSteps steps =
      soilbond::bondCriticalTimeSteps(twin, pairProperty("kn", type), pairProperty("kt", type), bond);
  critical = steps.critical;
  modes[0] = steps.normal;
  modes[1] = steps.shear;
  modes[2] = steps.bending;
  modes[3] = steps.twist;

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  if (comm->me == 0) {
    snprintf(message, sizeof(message),
             "fix parallel_bond/critical_step: bonded pair of type %d, radius %g m, mass %g kg: "
             "critical step %g s (normal %g, shear %g, bending %g, twist %g s)\n",
             type, radius, mass, critical, modes[0], modes[1], modes[2], modes[3]);
    if (screen) fputs(message, screen);
    if (logfile) fputs(message, logfile);
  }
}

double FixParallelBondCriticalStep::compute_vector(int n)
{
  return modes[n];
}

// The type pair's value of a `fix property/global ... peratomtypepair` the model reads.
double FixParallelBondCriticalStep::pairProperty(const char *name, int type) const
{
  FixPropertyGlobal *property = static_cast<FixPropertyGlobal *>(modify->find_fix_property(
      name, "property/global", "peratomtypepair", 0, 0, style, false));
  if (!property) {
    char message[256];
    snprintf(message, sizeof(message),
             "fix parallel_bond/critical_step: needs fix property/global %s peratomtypepair "
             "declared before it",
             name);
    error->all(FLERR, message);
  }
  return property->compute_array(type - 1, type - 1);
}
