// SPDX-License-Identifier: GPL-2.0-or-later
//
// Unit tests of the parallel-bond kernel: each break mode against its closed form for a two-ball
// bond driven quasi-statically, moment switches, transport of stored vectors under rigid motion,
// A/B order independence, Mohr–Coulomb shear strength, elastic energy return, critical time step,
// soil strength rules and input validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "parallel_bond_kernel.h"

namespace {

using soilbond::BondedPairInertia;
using soilbond::BondGeometry;
using soilbond::BondLoads;
using soilbond::BondParameters;
using soilbond::BondState;
using soilbond::BondStatus;
using soilbond::BreakMode;
using soilbond::kPi;
using soilbond::ParticleKinematics;
using soilbond::SoilProperties;
using soilbond::SoilStrengthRule;
using soilbond::Vec3;

// Coarse soil of the reproduction (c = 2 kPa, φ = 35°), paper-group bond stiffness, 5 mm balls.
constexpr double kSoilCohesion = 2.0e3;         // Pa
constexpr double kSoilFrictionAngle = 35.0;     // degrees
constexpr double kBondNormalStiffness = 1.0e7;  // Pa/m
constexpr double kBondShearStiffness = 4.0e6;   // Pa/m; unlike the normal one, so that a mix-up shows
constexpr double kBallRadius = 5.0e-3;          // m
constexpr double kTimeStep = 1.0e-5;            // s
constexpr int kStepsToBreak = 20000;            // quasi-static: the load grows by 1/20000 of the strength a step
constexpr double kClosedFormTolerance = 1e-3;

double tanDeg(double degrees) { return std::tan(degrees * kPi / 180.0); }

Vec3 vec(double x, double y, double z) { return Vec3{x, y, z}; }

// Rotation of v by angle about a unit axis (Rodrigues), the reference for rigid motion.
Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
  using soilbond::cross;
  using soilbond::dot;
  return v * std::cos(angle) + cross(axis, v) * std::sin(angle) + axis * (dot(axis, v) * (1.0 - std::cos(angle)));
}

double relativeDifference(const Vec3& a, const Vec3& b) { return soilbond::norm(a - b) / soilbond::norm(b); }

// Bond of the coarse soil with strengths from the given rule, both moments on.
BondParameters soilBond(SoilStrengthRule rule) {
  BondParameters p;
  p.bondRadiusMultiplier = 1.0;
  p.bondNormalStiffness = kBondNormalStiffness;
  p.bondShearStiffness = kBondShearStiffness;
  p.strength = soilbond::soilBondStrengths(rule, SoilProperties{kSoilCohesion, kSoilFrictionAngle, false, 0.0});
  p.bending = true;
  p.twisting = true;
  return p;
}

struct Ball {
  double position[3];
  double velocity[3];
  double angularVelocity[3];
  double radius;

  ParticleKinematics kinematics() const { return ParticleKinematics{position, velocity, angularVelocity, radius}; }
  Vec3 centre() const { return soilbond::loadVec3(position); }
};

// Where both balls are after a step and how they spin during it.
struct Pose {
  Vec3 centreA, centreB, spinA, spinB;
};

// Two balls bonded while touching along x, moved by prescribed steps. The velocity of a step is its
// chord divided by dt, as in velocity Verlet.
class BondedPair {
 public:
  BondedPair(const BondParameters& parameters, double radiusA, double radiusB)
      : a{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, radiusA},
        b{{radiusA + radiusB, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, radiusB},
        params(parameters),
        geometry(soilbond::makeBondGeometry(parameters.bondRadiusMultiplier, radiusA, radiusB)),
        state(soilbond::createBond(a.kinematics(), b.kinematics())) {}

  BondLoads moveTo(const Pose& pose) {
    place(a, pose.centreA, pose.spinA);
    place(b, pose.centreB, pose.spinB);
    return soilbond::advanceBond(state, params, geometry, kTimeStep, a.kinematics(), b.kinematics());
  }

  Ball a, b;
  BondParameters params;
  BondGeometry geometry;
  BondState state;

 private:
  static void place(Ball& ball, const Vec3& centre, const Vec3& spin) {
    storeVec3((centre - ball.centre()) * (1.0 / kTimeStep), ball.velocity);
    storeVec3(centre, ball.position);
    storeVec3(spin, ball.angularVelocity);
  }
};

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

const Vec3 kZero = {0.0, 0.0, 0.0};

Pose stretchPose(double stretch) { return Pose{kZero, vec(2.0 * kBallRadius + stretch, 0, 0), kZero, kZero}; }

// B slides around A at constant centre distance without spinning: pure shear at the contact point.
Pose slidePose(double distance, double angle) {
  return Pose{kZero, vec(distance * std::cos(angle), distance * std::sin(angle), 0), kZero, kZero};
}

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
// Stored vectors follow the bond

TEST(ParallelBondTransport, RigidRotationBuildsNoShearAndCarriesStoredVectors) {
  BondedPair pair(soilBond(SoilStrengthRule::TensionCutoff), kBallRadius, kBallRadius);
  const double distance = 2.0 * kBallRadius;
  // Preload: some shear (slide), bending and twist (counter-spin about an oblique axis).
  for (int k = 1; k <= 100; ++k) {
    Pose pose = slidePose(distance, k * 2e-5);
    pose.spinB = vec(3.0, 2.0, -4.0);
    pose.spinA = -pose.spinB;
    pair.moveTo(pose);
  }
  const BondState start = pair.state;
  ASSERT_GT(soilbond::norm(start.shearForce), 0.0);
  ASSERT_GT(soilbond::norm(start.bendingMoment), 0.0);
  ASSERT_NE(0.0, start.twistMoment);

  // A quarter turn about an oblique axis through the bond centre, 1e-4 rad a step, both balls spinning
  // with it. The motion's chord and the spin differ at O(angle³) a step, which accumulates to a few
  // 1e-7 of the preload here; an unrotated or first-order transport would miss by far more.
  const Vec3 axis = vec(0.3, 0.5, 1.0) * (1.0 / soilbond::norm(vec(0.3, 0.5, 1.0)));
  const double angleStep = 1e-4;
  const int steps = static_cast<int>(0.5 * kPi / angleStep);
  const Vec3 spin = axis * (angleStep / kTimeStep);
  const Vec3 centre = (pair.a.centre() + pair.b.centre()) * 0.5;
  const Vec3 armA = pair.a.centre() - centre;
  const Vec3 armB = pair.b.centre() - centre;
  for (int k = 1; k <= steps; ++k) {
    const double angle = k * angleStep;
    pair.moveTo(Pose{centre + rotate(armA, axis, angle), centre + rotate(armB, axis, angle), spin, spin});
    const double shear = soilbond::norm(pair.state.shearForce);
    ASSERT_NEAR(shear / soilbond::norm(start.shearForce), 1.0, 1e-6) << "step " << k;
    ASSERT_LT(std::fabs(soilbond::dot(pair.state.shearForce, pair.state.normal)), 1e-9 * shear) << "step " << k;
  }
  const double angle = steps * angleStep;
  EXPECT_LT(relativeDifference(pair.state.normal, rotate(start.normal, axis, angle)), 1e-12);
  EXPECT_LT(relativeDifference(pair.state.shearForce, rotate(start.shearForce, axis, angle)), 1e-6);
  EXPECT_LT(relativeDifference(pair.state.bendingMoment, rotate(start.bendingMoment, axis, angle)), 1e-8);
  EXPECT_NEAR(pair.state.twistMoment / start.twistMoment, 1.0, 1e-12);
  EXPECT_NEAR(pair.state.normalForce, start.normalForce, 1e-9 * soilbond::norm(start.shearForce));
}

TEST(ParallelBondTransport, RollingWithoutSlipBuildsNoShear) {
  // The smaller ball B rolls around A: its centre orbits at rate orbitRate while it spins so that its
  // material point at the contact does not move. Only bending builds up.
  const double radiusA = 5e-3, radiusB = 3e-3;
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  BondedPair pair(params, radiusA, radiusB);
  const double distance = radiusA + radiusB;
  const double angleStep = 1e-5;
  const double orbitRate = angleStep / kTimeStep;
  const Vec3 spinB = vec(0, 0, orbitRate * distance / radiusB);
  const int steps = 2000;
  for (int k = 1; k <= steps; ++k) {
    Pose pose = slidePose(distance, k * angleStep);
    pose.spinB = spinB;
    ASSERT_EQ(BreakMode::None, pair.moveTo(pose).breakMode) << "step " << k;
  }
  const double slidingShear = params.bondShearStiffness * pair.geometry.bondArea * distance * steps * angleStep;
  EXPECT_LT(soilbond::norm(pair.state.shearForce), 1e-6 * slidingShear);
  const double bending = params.bondNormalStiffness * pair.geometry.bondMomentOfInertia * spinB.z * steps * kTimeStep;
  EXPECT_NEAR(-pair.state.bendingMoment.z / bending, 1.0, 1e-9);
}

// ------------------------------------------------------------------------------------------------
// Order independence (MPI: both ranks must get the same bits) and balance of the loads

// A wandering motion of unequal balls that exercises every term of the bond.
Pose wanderingPose(int k) {
  const double t = k * kTimeStep;
  return Pose{vec(1e-4 * std::sin(50 * t), -2e-4 * t, 5e-5 * (std::cos(30 * t) - 1.0)),
              vec(9e-3 + 3e-4 * std::sin(40 * t), 2e-4 * std::sin(20 * t), -1e-4 * t),
              vec(2.0 * std::cos(25 * t), -1.5, 3.0 * std::sin(35 * t)),
              vec(-1.0, 2.5 * std::sin(45 * t), 0.7 * std::cos(15 * t))};
}

TEST(ParallelBondOrder, SwappingBallsNegatesForcesAndSwapsTorquesExactly) {
  BondParameters params = soilBond(SoilStrengthRule::MohrCoulomb);
  const double radiusA = 5e-3, radiusB = 4e-3;
  BondedPair forward(params, radiusA, radiusB);
  BondedPair swapped(params, radiusB, radiusA);
  // Same physical balls in the opposite role.
  swapped.a = forward.b;
  swapped.b = forward.a;
  swapped.state = soilbond::createBond(swapped.a.kinematics(), swapped.b.kinematics());

  int brokeAt = -1;
  for (int k = 1; k <= 40000 && brokeAt < 0; ++k) {
    const Pose pose = wanderingPose(k);
    const BondLoads f = forward.moveTo(pose);
    const BondLoads s = swapped.moveTo(Pose{pose.centreB, pose.centreA, pose.spinB, pose.spinA});
    ASSERT_EQ(f.breakMode, s.breakMode) << "step " << k;
    ASSERT_EQ(f.maxNormalStress, s.maxNormalStress) << "step " << k;
    ASSERT_EQ(f.maxShearStress, s.maxShearStress) << "step " << k;
    ASSERT_EQ(f.forceOnA.x, -s.forceOnA.x) << "step " << k;
    ASSERT_EQ(f.forceOnA.y, -s.forceOnA.y) << "step " << k;
    ASSERT_EQ(f.forceOnA.z, -s.forceOnA.z) << "step " << k;
    ASSERT_EQ(0.0, soilbond::norm(f.torqueOnA - s.torqueOnB)) << "step " << k;
    ASSERT_EQ(0.0, soilbond::norm(f.torqueOnB - s.torqueOnA)) << "step " << k;
    if (f.breakMode != BreakMode::None) brokeAt = k;
  }
  EXPECT_GT(brokeAt, 0) << "the motion should eventually break the bond";
}

TEST(ParallelBondOrder, LoadsConserveLinearAndAngularMomentum) {
  BondedPair pair(soilBond(SoilStrengthRule::TensionCutoff), 5e-3, 4e-3);
  for (int k = 1; k <= 1000; ++k) {
    const BondLoads loads = pair.moveTo(wanderingPose(k));
    ASSERT_EQ(BreakMode::None, loads.breakMode) << "step " << k;
    // Total torque about the origin: x_A × F_A + x_B × (−F_A) + τ_A + τ_B = 0.
    const Vec3 total =
        soilbond::cross(pair.a.centre() - pair.b.centre(), loads.forceOnA) + loads.torqueOnA + loads.torqueOnB;
    const double scale = soilbond::norm(loads.torqueOnA) + soilbond::norm(loads.torqueOnB);
    ASSERT_LT(soilbond::norm(total), 1e-12 * scale) << "step " << k;
  }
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

// ------------------------------------------------------------------------------------------------
// Elasticity

TEST(ParallelBondEnergy, LoadUnloadCycleReturnsTheStoredEnergy) {
  BondedPair pair(soilBond(SoilStrengthRule::TensionCutoff), 5e-3, 4e-3);
  // Stretch, shear, bend and twist together to about a third of the strength, then retrace.
  const Vec3 velocityB = vec(1.0, 0.6, -0.4) * 3e-3;  // m/s
  const Vec3 spinB = vec(0.8, 1.5, -1.1);             // rad/s
  const int legSteps = 1000;
  Vec3 centreA = pair.a.centre(), centreB = pair.b.centre();
  BondLoads previous = BondLoads();
  double workOut = 0.0, workCycle = 0.0, peakForce = 0.0;
  for (int k = 0; k < 2 * legSteps; ++k) {
    const double sense = k < legSteps ? 1.0 : -1.0;
    const Vec3 moveB = velocityB * (sense * kTimeStep);
    const Vec3 turnB = spinB * (sense * kTimeStep);
    centreB = centreB + moveB;
    const BondLoads loads = pair.moveTo(Pose{centreA, centreB, -spinB * sense, spinB * sense});
    ASSERT_EQ(BreakMode::None, loads.breakMode);
    // Work done by the bond on the balls over the step (trapezoid; A does not move, it turns by −turnB).
    const double work =
        soilbond::dot((previous.forceOnA + loads.forceOnA) * -0.5, moveB) +
        soilbond::dot((previous.torqueOnB - previous.torqueOnA + loads.torqueOnB - loads.torqueOnA) * 0.5, turnB);
    workCycle += work;
    if (k < legSteps) workOut += work;
    peakForce = std::max(peakForce, soilbond::norm(loads.forceOnA));
    previous = loads;
  }
  ASSERT_LT(workOut, 0.0) << "loading stores energy in the bond";
  // Retracing is exact for the normal force and second-order accurate for the incremental terms.
  EXPECT_LT(std::fabs(workCycle), 1e-5 * std::fabs(workOut));
  EXPECT_LT(soilbond::norm(previous.forceOnA), 1e-4 * peakForce);
}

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

// ------------------------------------------------------------------------------------------------
// Critical time step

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

TEST(SoilStrengthRules, NamesRoundTrip) {
  for (SoilStrengthRule rule :
       {SoilStrengthRule::TensionCutoff, SoilStrengthRule::Cohesion, SoilStrengthRule::MohrCoulomb}) {
    SoilStrengthRule parsed =
        rule == SoilStrengthRule::Cohesion ? SoilStrengthRule::MohrCoulomb : SoilStrengthRule::Cohesion;
    ASSERT_TRUE(soilbond::parseSoilStrengthRule(soilbond::soilStrengthRuleName(rule), parsed));
    EXPECT_EQ(rule, parsed);
  }
  EXPECT_STREQ("tension_cutoff", soilbond::soilStrengthRuleName(SoilStrengthRule::TensionCutoff));
  EXPECT_STREQ("mohr_coulomb", soilbond::soilStrengthRuleName(SoilStrengthRule::MohrCoulomb));
  SoilStrengthRule untouched = SoilStrengthRule::Cohesion;
  EXPECT_FALSE(soilbond::parseSoilStrengthRule("mohr-coulomb", untouched));
  EXPECT_EQ(SoilStrengthRule::Cohesion, untouched);
  EXPECT_STREQ("tension", soilbond::breakModeName(BreakMode::Tension));
  EXPECT_STREQ("twist", soilbond::breakModeName(BreakMode::Twist));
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

// ------------------------------------------------------------------------------------------------
// History layout

TEST(BondHistory, RoundTripAndLayout) {
  EXPECT_EQ(13, BondState::kHistorySize);
  double zeroed[BondState::kHistorySize] = {};
  EXPECT_EQ(BondStatus::NoBond, BondState::fromHistory(zeroed).status) << "a zeroed history means no bond";

  BondedPair pair(soilBond(SoilStrengthRule::TensionCutoff), 5e-3, 4e-3);
  for (int k = 1; k <= 100; ++k) pair.moveTo(wanderingPose(k));
  double history[BondState::kHistorySize];
  pair.state.toHistory(history);
  EXPECT_EQ(1.0, history[soilbond::kHistoryStatus]);
  EXPECT_EQ(pair.state.referenceDistance, history[soilbond::kHistoryReferenceDistance]);
  EXPECT_EQ(pair.state.normalForce, history[soilbond::kHistoryNormalForce]);
  EXPECT_EQ(pair.state.shearForce.z, history[soilbond::kHistoryShearForce + 2]);
  EXPECT_EQ(pair.state.twistMoment, history[soilbond::kHistoryTwistMoment]);
  EXPECT_EQ(pair.state.bendingMoment.x, history[soilbond::kHistoryBendingMoment]);

  // Continuing from the history gives the same bits as continuing from the state.
  BondedPair restored = pair;
  restored.state = BondState::fromHistory(history);
  for (int k = 101; k <= 200; ++k) {
    const BondLoads x = pair.moveTo(wanderingPose(k));
    const BondLoads y = restored.moveTo(wanderingPose(k));
    ASSERT_EQ(0.0, soilbond::norm(x.forceOnA - y.forceOnA));
    ASSERT_EQ(0.0, soilbond::norm(x.torqueOnB - y.torqueOnB));
  }
  breakBond(pair.state);
  pair.state.toHistory(history);
  EXPECT_EQ(2.0, history[soilbond::kHistoryStatus]);
}

}  // namespace
