// SPDX-License-Identifier: GPL-2.0-or-later
//
// Unit tests of what the parallel-bond kernel carries from step to step: stored vectors transported
// under rigid motion, A/B order independence (both MPI ranks of a pair get the same bits), the
// balance of the loads, elastic energy return, and the history layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bond_test_support.h"

namespace {

using namespace bondtest;

// Rotation of v by angle about a unit axis (Rodrigues), the reference for rigid motion.
Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
  using soilbond::cross;
  using soilbond::dot;
  return v * std::cos(angle) + cross(axis, v) * std::sin(angle) + axis * (dot(axis, v) * (1.0 - std::cos(angle)));
}

double relativeDifference(const Vec3& a, const Vec3& b) { return soilbond::norm(a - b) / soilbond::norm(b); }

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
