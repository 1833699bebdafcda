// SPDX-License-Identifier: GPL-2.0-or-later
//
// Shared fixture of the parallel-bond kernel tests: the coarse soil's bond, two balls bonded while
// touching along x, and the poses that drive them step by step.
#ifndef SOIL_BOND_TEST_SUPPORT_H
#define SOIL_BOND_TEST_SUPPORT_H

#include <cmath>

#include "parallel_bond_critical_step.h"
#include "parallel_bond_kernel.h"
#include "parallel_bond_soil_rules.h"
#include "parallel_bond_strength_scatter.h"

namespace bondtest {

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

inline double tanDeg(double degrees) { return std::tan(degrees * kPi / 180.0); }

inline Vec3 vec(double x, double y, double z) { return Vec3{x, y, z}; }

const Vec3 kZero = {0.0, 0.0, 0.0};

// Bond of the coarse soil with strengths from the given rule, both moments on.
inline BondParameters soilBond(SoilStrengthRule rule) {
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

// B slides around A at constant centre distance without spinning: pure shear at the contact point.
inline Pose slidePose(double distance, double angle) {
  return Pose{kZero, vec(distance * std::cos(angle), distance * std::sin(angle), 0), kZero, kZero};
}

}  // namespace bondtest

#endif  // SOIL_BOND_TEST_SUPPORT_H
