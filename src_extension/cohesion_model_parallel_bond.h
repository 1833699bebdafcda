// SPDX-License-Identifier: GPL-2.0-or-later
// cohesion parallel_bond: Potyondy–Cundall parallel bond with strengths given
// per type pair (fix property/global bondNormalStrength, bondShearStrength, Pa).

#ifdef COHESION_MODEL
COHESION_MODEL(COHESION_PARALLEL_BOND,parallel_bond,50)
#else

#ifndef SOIL_COHESION_MODEL_PARALLEL_BOND_H
#define SOIL_COHESION_MODEL_PARALLEL_BOND_H

#include "parallel_bond_contact.h"

namespace LIGGGHTS {
namespace ContactModels {

template <>
class CohesionModel<COHESION_PARALLEL_BOND> : public ParallelBondCohesion {
 public:
  CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *cmb)
    : ParallelBondCohesion(lmp, hsetup, cmb, STRENGTH_FROM_BOND_PROPERTIES,
                           "cohesion_model parallel_bond")
  {
  }
};

}
}

#endif
#endif
