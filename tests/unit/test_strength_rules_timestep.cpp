// SPDX-License-Identifier: GPL-2.0-or-later
//
// Unit tests of the parallel-bond kernel's strength rules and time step: the soil strength rules'
// closed forms, input validation messages, the critical time step and the normal-mode frequency
// it stands for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bond_test_support.h"

namespace {

using namespace bondtest;

// ------------------------------------------------------------------------------------------------
// Critical time step

TEST(ParallelBondEnergy, FreePairOscillatesAtTheNormalModeFrequency) {
  // Velocity Verlet on two unequal balls held only by the bond; the period is 2π times the normal
  // value of the critical time step (which is 1/ω).
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double density = 2650.0;
  const double radiusA = 5e-3, radiusB = 3e-3;
  const double massA = 4.0 / 3.0 * kPi * radiusA * radiusA * radiusA * density;
  const double massB = 4.0 / 3.0 * kPi * radiusB * radiusB * radiusB * density;
  const BondedPairInertia inertia = {massA,   massB,  0.4 * massA * radiusA * radiusA, 0.4 * massB * radiusB * radiusB,
                                     radiusA, radiusB};
  const double omegaInverse = soilbond::bondCriticalTimeSteps(inertia, 0.0, 0.0, params).normal;
  const double dt = omegaInverse / 100.0;

  BondedPair pair(params, radiusA, radiusB);
  Ball& a = pair.a;
  Ball& b = pair.b;
  b.position[0] += 1e-6;  // small stretch, far below the strength
  Vec3 forceOnA = kZero;
  int upCrossings = 0;
  double firstCrossing = 0.0, lastCrossing = 0.0;
  double previousStretch = 1e-6;
  for (int k = 1; k <= 20000; ++k) {
    for (int i = 0; i < 3; ++i) {
      a.velocity[i] += 0.5 * dt * (&forceOnA.x)[i] / massA;
      b.velocity[i] -= 0.5 * dt * (&forceOnA.x)[i] / massB;
      a.position[i] += dt * a.velocity[i];
      b.position[i] += dt * b.velocity[i];
    }
    forceOnA = soilbond::advanceBond(pair.state, params, pair.geometry, dt, a.kinematics(), b.kinematics()).forceOnA;
    for (int i = 0; i < 3; ++i) {
      a.velocity[i] += 0.5 * dt * (&forceOnA.x)[i] / massA;
      b.velocity[i] -= 0.5 * dt * (&forceOnA.x)[i] / massB;
    }
    const double stretch = soilbond::norm(b.centre() - a.centre()) - pair.state.referenceDistance;
    if (previousStretch < 0.0 && stretch >= 0.0) {
      const double crossing = (k - 1 + previousStretch / (previousStretch - stretch)) * dt;
      if (upCrossings == 0) firstCrossing = crossing;
      lastCrossing = crossing;
      ++upCrossings;
    }
    previousStretch = stretch;
  }
  ASSERT_GE(upCrossings, 10);
  const double period = (lastCrossing - firstCrossing) / (upCrossings - 1);
  EXPECT_NEAR(period / (2.0 * kPi * omegaInverse), 1.0, 1e-3);
}

TEST(ParallelBondTimeStep, EqualBallsKnownCase) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double r = kBallRadius;
  const double mass = 4.0 / 3.0 * kPi * r * r * r * 2650.0;
  const double inertia = 0.4 * mass * r * r;
  const double contactNormal = 1.0e4, contactShear = 0.5e4;  // N/m
  const soilbond::BondTimeSteps t = soilbond::bondCriticalTimeSteps(
      BondedPairInertia{mass, mass, inertia, inertia, r, r}, contactNormal, contactShear, params);

  // Reduced mass m/2, reduced inertia I/2; for a solid sphere r²/I = 2.5/m.
  const double area = kPi * r * r;
  const double normal = std::sqrt(0.5 * mass / (contactNormal + kBondNormalStiffness * area));
  const double shear = std::sqrt(0.5 * mass / ((contactShear + kBondShearStiffness * area) * 3.5));
  const double bending = std::sqrt(0.5 * inertia / (kBondNormalStiffness * kPi * r * r * r * r / 4.0));
  const double twist = std::sqrt(0.5 * inertia / (kBondShearStiffness * kPi * r * r * r * r / 2.0));
  EXPECT_NEAR(t.normal / normal, 1.0, 1e-12);
  EXPECT_NEAR(t.shear / shear, 1.0, 1e-12);
  EXPECT_NEAR(t.bending / bending, 1.0, 1e-12);
  EXPECT_NEAR(t.twist / twist, 1.0, 1e-12);
  const double joint = 1.0 / std::sqrt(1.0 / (shear * shear) + 1.0 / (bending * bending));
  EXPECT_NEAR(t.critical / std::min(std::min(normal, twist), joint), 1.0, 1e-12);
  EXPECT_LE(t.critical, std::min(std::min(t.normal, t.shear), std::min(t.bending, t.twist)));
  // The numbers of this case (5 mm quartz balls, 10 kN/m contact, 1e7 and 4e6 Pa/m bond).
  EXPECT_NEAR(t.normal, 2.53623e-4, 1e-9);
  EXPECT_NEAR(t.critical, 1.90634e-4, 1e-9);
}

// ------------------------------------------------------------------------------------------------
// Soil strength rules and validation

TEST(SoilStrengthRules, ClosedForms) {
  const double c = kSoilCohesion;
  const double apex = c / tanDeg(kSoilFrictionAngle);
  const SoilProperties soil = {c, kSoilFrictionAngle, false, 0.0};

  const soilbond::BondStrengths cutoff = soilbond::soilBondStrengths(SoilStrengthRule::TensionCutoff, soil);
  EXPECT_NEAR(cutoff.bondNormalStrength, 2856.296, 1e-3);
  EXPECT_NEAR(cutoff.bondNormalStrength, apex, 1e-12 * apex);
  EXPECT_EQ(c, cutoff.bondShearStrength);
  EXPECT_EQ(0.0, cutoff.bondShearFriction);

  const soilbond::BondStrengths cohesion = soilbond::soilBondStrengths(SoilStrengthRule::Cohesion, soil);
  EXPECT_EQ(c, cohesion.bondNormalStrength);
  EXPECT_EQ(c, cohesion.bondShearStrength);
  EXPECT_EQ(0.0, cohesion.bondShearFriction);

  const soilbond::BondStrengths mohr = soilbond::soilBondStrengths(SoilStrengthRule::MohrCoulomb, soil);
  EXPECT_NEAR(mohr.bondNormalStrength, apex, 1e-12 * apex);
  EXPECT_EQ(c, mohr.bondShearStrength);
  EXPECT_NEAR(mohr.bondShearFriction, 0.7002075, 1e-7);

  const SoilProperties withTensile = {c, kSoilFrictionAngle, true, 1500.0};
  EXPECT_EQ(1500.0, soilbond::soilBondStrengths(SoilStrengthRule::TensionCutoff, withTensile).bondNormalStrength);
  EXPECT_EQ(1500.0, soilbond::soilBondStrengths(SoilStrengthRule::MohrCoulomb, withTensile).bondNormalStrength);
}

TEST(SoilStrengthRules, ValidationMessages) {
  const SoilStrengthRule rule = SoilStrengthRule::TensionCutoff;
  EXPECT_EQ(nullptr, soilbond::validateSoilProperties(rule, SoilProperties{2e3, 35.0, false, 0.0}));
  EXPECT_EQ(nullptr, soilbond::validateSoilProperties(rule, SoilProperties{2e3, 35.0, true, 1e3}));
  const char* frictionMessage = "soilFrictionAngle must be in (0, 90) degrees";
  for (double phi : {0.0, -5.0, 90.0, 120.0, std::nan("")})
    EXPECT_STREQ(frictionMessage, soilbond::validateSoilProperties(rule, SoilProperties{2e3, phi, false, 0.0}));
  for (double c : {0.0, -1.0, std::nan("")})
    EXPECT_STREQ("soilCohesion must be > 0 (Pa)",
                 soilbond::validateSoilProperties(rule, SoilProperties{c, 35.0, false, 0.0}));
  EXPECT_STREQ("soilTensileStrength must be > 0 (Pa)",
               soilbond::validateSoilProperties(rule, SoilProperties{2e3, 35.0, true, 0.0}));
  const char* unused =
      soilbond::validateSoilProperties(SoilStrengthRule::Cohesion, SoilProperties{2e3, 35.0, true, 1e3});
  ASSERT_NE(nullptr, unused);
  EXPECT_NE(nullptr, std::strstr(unused, "soilTensileStrength"));
}

TEST(BondParameterValidation, Messages) {
  const BondParameters good = soilBond(SoilStrengthRule::MohrCoulomb);
  EXPECT_EQ(nullptr, soilbond::validateBondParameters(good));
  BondParameters p = good;
  p.bondRadiusMultiplier = 0.0;
  EXPECT_STREQ("bondRadiusMultiplier must be > 0", soilbond::validateBondParameters(p));
  p = good;
  p.bondNormalStiffness = -1.0;
  EXPECT_STREQ("bondNormalStiffness must be > 0 (Pa/m)", soilbond::validateBondParameters(p));
  p = good;
  p.bondShearStiffness = std::nan("");
  EXPECT_STREQ("bondShearStiffness must be > 0 (Pa/m)", soilbond::validateBondParameters(p));
  p = good;
  p.strength.bondNormalStrength = 0.0;
  EXPECT_STREQ("bondNormalStrength must be > 0 (Pa)", soilbond::validateBondParameters(p));
  p = good;
  p.strength.bondShearStrength = -3.0;
  EXPECT_STREQ("bondShearStrength must be > 0 (Pa)", soilbond::validateBondParameters(p));
  p = good;
  p.strength.bondShearFriction = -0.1;
  EXPECT_NE(nullptr, soilbond::validateBondParameters(p));
}

}  // namespace
