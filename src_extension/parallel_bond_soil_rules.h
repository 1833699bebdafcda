// SPDX-License-Identifier: GPL-2.0-or-later
//
// Bond strengths from the soil's cohesion c and friction angle phi (cohesion parallel_bond/soil):
// the strength rules and their validation; plain C++11, no LIGGGHTS dependency
// (parallel_bond_kernel.h).

#ifndef SOILBOND_PARALLEL_BOND_SOIL_RULES_H
#define SOILBOND_PARALLEL_BOND_SOIL_RULES_H

#include <cmath>

#include "parallel_bond_kernel.h"

namespace soilbond {

// Bond strengths from soil properties (`cohesion parallel_bond/soil`)
//
// The Mohr–Coulomb envelope τ = c + σ·tan φ of the soil gives two intrinsic stresses: its tensile
// apex c·cot φ and its shear strength at zero normal stress c. The rule says how they become bond
// strengths:
//   TensionCutoff (default): σ̄_c = c·cot φ (or soilTensileStrength), c̄ = c, tan φ̄ = 0
//   Cohesion:                σ̄_c = c̄ = c, tan φ̄ = 0
//   MohrCoulomb:             σ̄_c = c·cot φ (or soilTensileStrength), c̄ = c, tan φ̄ = tan φ

enum class SoilStrengthRule { TensionCutoff, Cohesion, MohrCoulomb };

struct SoilProperties {
  double soilCohesion;          // c (Pa), > 0
  double soilFrictionAngle;     // φ (degrees), 0 < φ < 90
  bool hasSoilTensileStrength;  // the user gave soilTensileStrength
  double soilTensileStrength;   // (Pa), > 0; replaces c·cot φ when given
};

// Message for the first invalid property, or nullptr when all are valid.
inline const char* validateSoilProperties(SoilStrengthRule rule, const SoilProperties& soil) {
  if (!(soil.soilCohesion > 0.0)) return "soilCohesion must be > 0 (Pa)";
  if (!(soil.soilFrictionAngle > 0.0 && soil.soilFrictionAngle < 90.0))
    return "soilFrictionAngle must be in (0, 90) degrees";
  if (soil.hasSoilTensileStrength) {
    if (!(soil.soilTensileStrength > 0.0)) return "soilTensileStrength must be > 0 (Pa)";
    // One source of truth: a value the rule would silently ignore is an input error.
    if (rule == SoilStrengthRule::Cohesion)
      return "soilTensileStrength is not used by the cohesion rule (tension_cutoff off: bond strengths = soilCohesion)";
  }
  return nullptr;
}

// Bond strengths for valid soil properties (see validateSoilProperties).
inline BondStrengths soilBondStrengths(SoilStrengthRule rule, const SoilProperties& soil) {
  const double c = soil.soilCohesion;
  const double tanPhi = std::tan(soil.soilFrictionAngle * (kPi / 180.0));
  const double tensileApex = soil.hasSoilTensileStrength ? soil.soilTensileStrength : c / tanPhi;
  BondStrengths s = {tensileApex, c, 0.0};
  if (rule == SoilStrengthRule::Cohesion) s.bondNormalStrength = c;
  if (rule == SoilStrengthRule::MohrCoulomb) s.bondShearFriction = tanPhi;
  return s;
}

}  // namespace soilbond

#endif  // SOILBOND_PARALLEL_BOND_SOIL_RULES_H
