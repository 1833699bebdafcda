// SPDX-License-Identifier: GPL-2.0-or-later
//
// Critical time step of a bonded pair of spheres: the translation, shear, bending and twist
// modes of the bond springs with the contact springs in parallel (src_extension/README.md,
// "Critical time step"); plain C++11, no LIGGGHTS dependency (parallel_bond_kernel.h).

#ifndef SOILBOND_PARALLEL_BOND_CRITICAL_STEP_H
#define SOILBOND_PARALLEL_BOND_CRITICAL_STEP_H

#include <cmath>

#include "parallel_bond_kernel.h"

namespace soilbond {

struct BondedPairInertia {
  double massA, massB;                        // (kg)
  double momentOfInertiaA, momentOfInertiaB;  // (kg·m²)
  double radiusA, radiusB;                    // (m); also the lever arms of the shear springs
};

// Each value is 1/ω (s) of one vibration mode of the isolated bonded pair, i.e. PFC's √(m/k) with
// the pair's exact effective mass. Each mode is one spring k acting along a direction g of the
// pair's degrees of freedom, whose only frequency is ω² = k·gᵀM⁻¹g:
//   normal:  ω² = (k_n,contact + k̄_n·Ā)·(1/m_A + 1/m_B)          (reduced mass m_A·m_B/(m_A+m_B))
//   shear:   ω² = (k_s,contact + k̄_s·Ā)·(1/m_A + 1/m_B + r_A²/I_A + r_B²/I_B)
//            (the shear spring also spins both balls through its lever arm r)
//   bending: ω² = k̄_n·Ī·(1/I_A + 1/I_B)
//   twist:   ω² = k̄_s·J̄·(1/I_A + 1/I_B)
// Shear and bending move the same degrees of freedom (translation in, rotation about, one tangent
// axis), so their joint frequency is bounded by √(ω_s² + ω_b²); `critical` is the smallest of the
// normal, twist and this joint value. The reduced mass is below the smaller mass (half of it for
// equal balls: as if the ball were held by such springs on two sides). Central differences are
// stable up to 2/ω for one mode, so `critical` keeps a factor 2 of margin for balls with more
// bonds and contacts; the host still applies its own safety factor (PFC: about 0.8).
struct BondTimeSteps {
  double normal, shear, bending, twist;
  double critical;
};

inline BondTimeSteps bondCriticalTimeSteps(const BondedPairInertia& pair, double contactNormalStiffness,
                                           double contactShearStiffness, const BondParameters& params) {
  const BondGeometry g = makeBondGeometry(params.bondRadiusMultiplier, pair.radiusA, pair.radiusB);
  const double inverseMass = 1.0 / pair.massA + 1.0 / pair.massB;
  const double inverseInertia = 1.0 / pair.momentOfInertiaA + 1.0 / pair.momentOfInertiaB;
  const double rollingInverseMass =
      pair.radiusA * pair.radiusA / pair.momentOfInertiaA + pair.radiusB * pair.radiusB / pair.momentOfInertiaB;
  const double normalSq = (contactNormalStiffness + params.bondNormalStiffness * g.bondArea) * inverseMass;
  const double shearSq =
      (contactShearStiffness + params.bondShearStiffness * g.bondArea) * (inverseMass + rollingInverseMass);
  const double bendingSq = params.bondNormalStiffness * g.bondMomentOfInertia * inverseInertia;
  const double twistSq = params.bondShearStiffness * g.bondPolarMoment * inverseInertia;
  const double fastestSq = std::max(std::max(normalSq, twistSq), shearSq + bendingSq);
  BondTimeSteps t = {1.0 / std::sqrt(normalSq), 1.0 / std::sqrt(shearSq), 1.0 / std::sqrt(bendingSq),
                     1.0 / std::sqrt(twistSq), 1.0 / std::sqrt(fastestSq)};
  return t;
}

}  // namespace soilbond

#endif  // SOILBOND_PARALLEL_BOND_CRITICAL_STEP_H
