// SPDX-License-Identifier: GPL-2.0-or-later
//
// Unit tests of the parallel-bond kernel's breaks: each break mode against its closed form for a
// two-ball bond driven quasi-statically, the larger stress ratio deciding, broken bonds staying
// broken, the moment switches, and the Mohr–Coulomb shear strength under compression.
#include <gtest/gtest.h>

#include "bond_test_support.h"

namespace {

using namespace bondtest;

constexpr int kStepsToBreak = 20000;  // quasi-static: the load grows by 1/20000 of the strength a step
constexpr double kClosedFormTolerance = 1e-3;

struct BreakRecord {
  int breakStep;         // step at which the bond broke, or -1
  BondLoads lastIntact;  // loads of the step before the break
  BondLoads atBreak;
};

template <class Motion>
BreakRecord driveToBreak(BondedPair& pair, Motion motion, int maxSteps) {
  BreakRecord record = {-1, BondLoads(), BondLoads()};
  for (int step = 1; step <= maxSteps; ++step) {
    const BondLoads loads = pair.moveTo(motion(step));
    if (loads.breakMode != BreakMode::None) {
      record.breakStep = step;
      record.atBreak = loads;
      return record;
    }
    record.lastIntact = loads;
  }
  return record;
}

Pose stretchPose(double stretch) { return Pose{kZero, vec(2.0 * kBallRadius + stretch, 0, 0), kZero, kZero}; }

// Equal and opposite spins of the two balls: relative rotation, no motion of the contact point.
Pose counterSpinPose(const Vec3& spinB) { return Pose{kZero, vec(2.0 * kBallRadius, 0, 0), -spinB, spinB}; }

// The drives below reach the closed-form breaking displacement (strength / stiffness) at step
// kStepsToBreak, so the break step checks the stiffness and the load checks the strength.
void expectBreakAt(const BreakRecord& record, double closedFormLoad, double lastIntactLoad, double strength,
                   double breakStress, BreakMode mode) {
  ASSERT_GT(record.breakStep, 0) << "never broke";
  EXPECT_NEAR(static_cast<double>(record.breakStep) / kStepsToBreak, 1.0, kClosedFormTolerance);
  EXPECT_EQ(mode, record.atBreak.breakMode) << soilbond::breakModeName(record.atBreak.breakMode);
  EXPECT_LE(lastIntactLoad, closedFormLoad);
  EXPECT_NEAR(lastIntactLoad / closedFormLoad, 1.0, kClosedFormTolerance);
  EXPECT_GE(breakStress, strength);
  EXPECT_NEAR(breakStress / strength, 1.0, kClosedFormTolerance);
}

TEST(ParallelBondGeometry, SectionOfTheSmallerBall) {
  const BondGeometry g = soilbond::makeBondGeometry(0.8, 5e-3, 4e-3);
  const double radius = 0.8 * 4e-3;
  EXPECT_DOUBLE_EQ(radius, g.bondRadius);
  EXPECT_DOUBLE_EQ(kPi * radius * radius, g.bondArea);
  EXPECT_DOUBLE_EQ(kPi * std::pow(radius, 4) / 4.0, g.bondMomentOfInertia);
  EXPECT_DOUBLE_EQ(kPi * std::pow(radius, 4) / 2.0, g.bondPolarMoment);
  const BondGeometry swapped = soilbond::makeBondGeometry(0.8, 4e-3, 5e-3);
  EXPECT_EQ(g.bondArea, swapped.bondArea);
}

// ------------------------------------------------------------------------------------------------
// Closed-form breaks

TEST(ParallelBondBreak, PureTensionBreaksAtStrengthTimesArea) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double strength = params.strength.bondNormalStrength;
  BondedPair pair(params, kBallRadius, kBallRadius);
  const double stretchStep = soilbond::maxIntactStretch(params) / kStepsToBreak;
  const BreakRecord r = driveToBreak(
      pair, [&](int k) { return stretchPose(k * stretchStep); }, 2 * kStepsToBreak);

  // A stretched bond pulls A towards B.
  EXPECT_GT(r.lastIntact.forceOnA.x, 0.0);
  expectBreakAt(r, strength * pair.geometry.bondArea, soilbond::norm(r.lastIntact.forceOnA), strength,
                r.atBreak.maxNormalStress, BreakMode::Tension);
  EXPECT_EQ(BondStatus::Broken, pair.state.status);
  EXPECT_EQ(0.0, soilbond::norm(r.atBreak.forceOnA)) << "a breaking bond transmits nothing in that step";
  EXPECT_STREQ("tension", soilbond::breakModeName(BreakMode::Tension)) << "the mode's name in the broken-bond log";
}

TEST(ParallelBondBreak, PureShearBreaksAtStrengthTimesArea) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double strength = params.strength.bondShearStrength;
  BondedPair pair(params, kBallRadius, kBallRadius);
  const double distance = 2.0 * kBallRadius;
  const double breakArc = strength / params.bondShearStiffness;
  const double angleStep = breakArc / distance / kStepsToBreak;
  const BreakRecord r = driveToBreak(
      pair, [&](int k) { return slidePose(distance, k * angleStep); }, 2 * kStepsToBreak);

  expectBreakAt(r, strength * pair.geometry.bondArea, soilbond::norm(r.lastIntact.forceOnA), strength,
                r.atBreak.maxShearStress, BreakMode::Shear);
  // B slides towards +y: the bond holds it back and drags A along.
  EXPECT_GT(r.lastIntact.forceOnA.y, 0.0);
  // The shear force acts at the contact point, a lever arm r from each centre.
  EXPECT_NEAR(soilbond::norm(r.lastIntact.torqueOnA) / (kBallRadius * soilbond::norm(r.lastIntact.forceOnA)), 1.0,
              1e-6);
}

TEST(ParallelBondBreak, PureBendingBreaksAtStrengthTimesInertiaOverRadius) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double strength = params.strength.bondNormalStrength;
  BondedPair pair(params, kBallRadius, kBallRadius);
  const BondGeometry& g = pair.geometry;
  const double breakAngle =
      strength * g.bondMomentOfInertia / g.bondRadius / (params.bondNormalStiffness * g.bondMomentOfInertia);
  const double spin = 0.5 * breakAngle / kStepsToBreak / kTimeStep;
  const BreakRecord r = driveToBreak(
      pair, [&](int) { return counterSpinPose(vec(0, 0, spin)); }, 2 * kStepsToBreak);

  expectBreakAt(r, strength * g.bondMomentOfInertia / g.bondRadius, soilbond::norm(r.lastIntact.torqueOnB), strength,
                r.atBreak.maxNormalStress, BreakMode::Bending);
  EXPECT_EQ(0.0, soilbond::norm(r.lastIntact.forceOnA));
  // The moment on B resists B's spin (about +z); A gets the opposite.
  EXPECT_LT(r.lastIntact.torqueOnB.z, 0.0);
  EXPECT_EQ(-r.lastIntact.torqueOnB.z, r.lastIntact.torqueOnA.z);
}

TEST(ParallelBondBreak, PureTwistBreaksAtStrengthTimesPolarMomentOverRadius) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double strength = params.strength.bondShearStrength;
  BondedPair pair(params, kBallRadius, kBallRadius);
  const BondGeometry& g = pair.geometry;
  const double breakAngle =
      strength * g.bondPolarMoment / g.bondRadius / (params.bondShearStiffness * g.bondPolarMoment);
  const double spin = 0.5 * breakAngle / kStepsToBreak / kTimeStep;
  const BreakRecord r = driveToBreak(
      pair, [&](int) { return counterSpinPose(vec(spin, 0, 0)); }, 2 * kStepsToBreak);

  expectBreakAt(r, strength * g.bondPolarMoment / g.bondRadius, soilbond::norm(r.lastIntact.torqueOnB), strength,
                r.atBreak.maxShearStress, BreakMode::Twist);
  EXPECT_EQ(0.0, soilbond::norm(r.lastIntact.forceOnA));
  EXPECT_LT(r.lastIntact.torqueOnB.x, 0.0);
  EXPECT_STREQ("twist", soilbond::breakModeName(BreakMode::Twist)) << "the mode's name in the broken-bond log";
}

TEST(ParallelBondBreak, WhenBothCriteriaFailTheLargerRatioDecides) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double distance = 2.0 * kBallRadius;
  // One violent step that stretches and slides: ratios (tension, shear) of (3, 2) and (2, 3).
  const double stretchRatios[] = {3.0, 2.0};
  for (double tensionRatio : stretchRatios) {
    const double shearRatio = 5.0 - tensionRatio;
    BondedPair pair(params, kBallRadius, kBallRadius);
    const double stretch = tensionRatio * soilbond::maxIntactStretch(params);
    const double slide = shearRatio * params.strength.bondShearStrength / params.bondShearStiffness;
    const BondLoads loads = pair.moveTo(Pose{kZero, vec(distance + stretch, slide, 0), kZero, kZero});
    EXPECT_GT(loads.maxNormalStress, params.strength.bondNormalStrength);
    EXPECT_GT(loads.maxShearStress, params.strength.bondShearStrength);
    EXPECT_EQ(tensionRatio > shearRatio ? BreakMode::Tension : BreakMode::Shear, loads.breakMode)
        << soilbond::breakModeName(loads.breakMode);
  }
}

TEST(ParallelBondBreak, BrokenBondStaysBrokenAndTransmitsNothing) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  BondedPair pair(params, kBallRadius, kBallRadius);
  const double stretchStep = soilbond::maxIntactStretch(params) / 100;
  const BreakRecord r = driveToBreak(
      pair, [&](int k) { return stretchPose(k * stretchStep); }, 200);
  ASSERT_GT(r.breakStep, 0);
  // Back to the creation pose and beyond into compression: the bond does not re-form.
  for (int k = 200; k >= -50; --k) {
    const BondLoads loads = pair.moveTo(stretchPose(k * stretchStep));
    EXPECT_EQ(0.0, soilbond::norm(loads.forceOnA));
    EXPECT_EQ(BreakMode::None, loads.breakMode);
  }
  EXPECT_EQ(BondStatus::Broken, pair.state.status);
}

TEST(ParallelBondBreak, NoBondGivesNoLoads) {
  BondedPair pair(soilBond(SoilStrengthRule::TensionCutoff), kBallRadius, kBallRadius);
  pair.state = BondState();
  const BondLoads loads = pair.moveTo(stretchPose(1e-3));
  EXPECT_EQ(0.0, soilbond::norm(loads.forceOnA));
  EXPECT_EQ(BondStatus::NoBond, pair.state.status);
}

// ------------------------------------------------------------------------------------------------
// Moment switches

TEST(ParallelBondSwitches, BendingOffBuildsNoBendingMoment) {
  BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  params.bending = false;
  BondedPair pair(params, kBallRadius, kBallRadius);
  // Twice the rotation that breaks a bending bond.
  const double spin = soilbond::maxIntactStretch(params) / kBallRadius / kStepsToBreak / kTimeStep;
  const BreakRecord r = driveToBreak(
      pair, [&](int) { return counterSpinPose(vec(0, spin, 0)); }, 2 * kStepsToBreak);
  EXPECT_EQ(-1, r.breakStep);
  EXPECT_EQ(0.0, soilbond::norm(r.lastIntact.torqueOnA));
  EXPECT_EQ(0.0, soilbond::norm(r.lastIntact.torqueOnB));
  EXPECT_EQ(0.0, r.lastIntact.maxNormalStress);
  EXPECT_EQ(0.0, soilbond::norm(pair.state.bendingMoment));
}

TEST(ParallelBondSwitches, TwistingOffBuildsNoTwistingMoment) {
  BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  params.twisting = false;
  BondedPair pair(params, kBallRadius, kBallRadius);
  const double spin =
      params.strength.bondShearStrength / (params.bondShearStiffness * kBallRadius) / kStepsToBreak / kTimeStep;
  const BreakRecord r = driveToBreak(
      pair, [&](int) { return counterSpinPose(vec(spin, 0, 0)); }, 2 * kStepsToBreak);
  EXPECT_EQ(-1, r.breakStep);
  EXPECT_EQ(0.0, soilbond::norm(r.lastIntact.torqueOnB));
  EXPECT_EQ(0.0, r.lastIntact.maxShearStress);
  EXPECT_EQ(0.0, pair.state.twistMoment);
}

TEST(ParallelBondSwitches, BendingOffStillTwistsAndTwistingOffStillBends) {
  BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  params.bending = false;
  BondedPair twisted(params, kBallRadius, kBallRadius);
  twisted.moveTo(counterSpinPose(vec(1.0, 1.0, 0)));
  EXPECT_NE(0.0, twisted.state.twistMoment);
  EXPECT_EQ(0.0, soilbond::norm(twisted.state.bendingMoment));

  params.bending = true;
  params.twisting = false;
  BondedPair bent(params, kBallRadius, kBallRadius);
  bent.moveTo(counterSpinPose(vec(1.0, 1.0, 0)));
  EXPECT_EQ(0.0, bent.state.twistMoment);
  EXPECT_NE(0.0, soilbond::norm(bent.state.bendingMoment));
}

// ------------------------------------------------------------------------------------------------
// Mohr–Coulomb bond shear strength

// Compresses the bond to the given normal stress, then slides B around A until the bond breaks.
BreakRecord shearUnderCompression(const BondParameters& params, double compressiveStress) {
  BondedPair pair(params, kBallRadius, kBallRadius);
  const double shortening = compressiveStress / params.bondNormalStiffness;
  const int compressionSteps = 1000;
  for (int k = 1; k <= compressionSteps; ++k) pair.moveTo(stretchPose(-shortening * k / compressionSteps));
  const double distance = 2.0 * kBallRadius - shortening;
  const double expectedStrength =
      params.strength.bondShearStrength + compressiveStress * params.strength.bondShearFriction;
  const double angleStep = expectedStrength / params.bondShearStiffness / distance / kStepsToBreak;
  return driveToBreak(
      pair, [&](int k) { return slidePose(distance, k * angleStep); }, 2 * kStepsToBreak);
}

TEST(ParallelBondMohrCoulomb, ShearStrengthGrowsWithCompression) {
  const BondParameters params = soilBond(SoilStrengthRule::MohrCoulomb);
  ASSERT_NEAR(params.strength.bondShearFriction, tanDeg(kSoilFrictionAngle), 1e-15);
  for (double compressiveStress : {0.0, kSoilCohesion, 3.0 * kSoilCohesion}) {
    const BreakRecord r = shearUnderCompression(params, compressiveStress);
    const double expected = kSoilCohesion + compressiveStress * tanDeg(kSoilFrictionAngle);
    ASSERT_GT(r.breakStep, 0);
    EXPECT_EQ(BreakMode::Shear, r.atBreak.breakMode);
    EXPECT_NEAR(r.atBreak.maxShearStress / expected, 1.0, 0.01) << "compression " << compressiveStress;
    EXPECT_NEAR(r.lastIntact.maxNormalStress, -compressiveStress, 1e-6 * kSoilCohesion);
  }
}

TEST(ParallelBondMohrCoulomb, PlainBondShearStrengthIgnoresCompression) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const BreakRecord r = shearUnderCompression(params, 3.0 * kSoilCohesion);
  ASSERT_GT(r.breakStep, 0);
  EXPECT_NEAR(r.atBreak.maxShearStress / kSoilCohesion, 1.0, kClosedFormTolerance);
}

TEST(ParallelBondMohrCoulomb, TensionDoesNotLowerShearStrength) {
  const BondParameters params = soilBond(SoilStrengthRule::MohrCoulomb);
  BondedPair pair(params, kBallRadius, kBallRadius);
  const double stretch = 0.5 * soilbond::maxIntactStretch(params);
  for (int k = 1; k <= 1000; ++k) pair.moveTo(stretchPose(stretch * k / 1000));
  const double distance = 2.0 * kBallRadius + stretch;
  const double angleStep = kSoilCohesion / params.bondShearStiffness / distance / kStepsToBreak;
  const BreakRecord r = driveToBreak(
      pair, [&](int k) { return slidePose(distance, k * angleStep); }, 2 * kStepsToBreak);
  EXPECT_EQ(BreakMode::Shear, r.atBreak.breakMode);
  EXPECT_NEAR(r.atBreak.maxShearStress / kSoilCohesion, 1.0, kClosedFormTolerance);
}

}  // namespace
