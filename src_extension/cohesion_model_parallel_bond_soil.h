// SPDX-License-Identifier: GPL-2.0-or-later
// cohesion parallel_bond/soil: the parallel bond with strengths derived from the
// soil's cohesion c (soilCohesion, Pa) and friction angle phi (soilFrictionAngle,
// degrees); settings tension_cutoff on|off and mohr_coulomb on|off pick the rule.

#ifdef COHESION_MODEL
COHESION_MODEL(COHESION_PARALLEL_BOND_SOIL,parallel_bond/soil,51)
#else

#ifndef SOIL_COHESION_MODEL_PARALLEL_BOND_SOIL_H
#define SOIL_COHESION_MODEL_PARALLEL_BOND_SOIL_H

#include "parallel_bond_contact.h"

namespace LIGGGHTS {
namespace ContactModels {

template <>
class CohesionModel<COHESION_PARALLEL_BOND_SOIL> : public ParallelBondCohesion {
 public:
  CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *cmb)
    : ParallelBondCohesion(lmp, hsetup, cmb, STRENGTH_FROM_SOIL_PROPERTIES,
                           "cohesion_model parallel_bond/soil")
  {
  }
};

}
}

#endif
#endif
