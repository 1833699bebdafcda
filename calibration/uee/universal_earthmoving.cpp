// SPDX-License-Identifier: GPL-2.0-or-later
#include "universal_earthmoving.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace soiluee {

namespace {

constexpr double kPi = 3.14159265358979323846;

double toRadians(double degrees) { return degrees * kPi / 180.0; }
double toDegrees(double radians) { return radians * 180.0 / kPi; }
double cot(double angle) { return std::cos(angle) / std::sin(angle); }

// NaN fails every comparison, so `acceptable` is false for it and it is rejected with the rest.
void require(bool acceptable, double value, CuttingInput input, const char* description, const char* range) {
  if (acceptable && std::isfinite(value)) return;
  std::ostringstream message;
  message << description << " = " << value << " is outside its valid range " << range;
  throw InvalidCuttingInput(input, message.str());
}

// P(beta) can have several local minima once crescents and adhesion are added, so a scan finds the lowest basin
// and golden-section search then polishes it. Only interior points of (0, upper) are evaluated.
template <class Objective>
double minimiseOverFailureAngle(Objective&& objective, double upper) {
  constexpr int kScanPoints = 720;
  const double step = upper / kScanPoints;
  int lowest = 0;
  double lowestValue = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kScanPoints; ++i) {
    const double value = objective((i + 0.5) * step);
    if (value < lowestValue) {
      lowestValue = value;
      lowest = i;
    }
  }
  double lo = std::max(0.0, (lowest - 0.5) * step);
  double hi = std::min(upper, (lowest + 1.5) * step);
  const double goldenFraction = (std::sqrt(5.0) - 1.0) / 2.0;
  double left = hi - goldenFraction * (hi - lo);
  double right = lo + goldenFraction * (hi - lo);
  double leftValue = objective(left);
  double rightValue = objective(right);
  while (hi - lo > 1e-12) {
    if (leftValue < rightValue) {
      hi = right;
      right = left;
      rightValue = leftValue;
      left = hi - goldenFraction * (hi - lo);
      leftValue = objective(left);
    } else {
      lo = left;
      left = right;
      leftValue = rightValue;
      right = lo + goldenFraction * (hi - lo);
      rightValue = objective(right);
    }
  }
  return 0.5 * (lo + hi);
}

using TermMember = double EarthmovingTerms::*;
constexpr TermMember kChartTerms[] = {&EarthmovingTerms::weight, &EarthmovingTerms::cohesion,
                                      &EarthmovingTerms::inertia, &EarthmovingTerms::surcharge};
constexpr TermMember kAllTerms[] = {&EarthmovingTerms::weight, &EarthmovingTerms::cohesion,
                                    &EarthmovingTerms::inertia, &EarthmovingTerms::adhesion,
                                    &EarthmovingTerms::surcharge};

}  // namespace

InvalidCuttingInput::InvalidCuttingInput(CuttingInput input, const std::string& message)
    : std::invalid_argument(message), input_(input) {}

void validate(const CuttingProblem& p) {
  require(p.toolWidth > 0, p.toolWidth, CuttingInput::ToolWidth, "tool width w [m]", "w > 0 m");
  require(p.rakeAngleDeg > 0 && p.rakeAngleDeg <= 90, p.rakeAngleDeg, CuttingInput::RakeAngle,
          "rake angle alpha [deg]", "0 < alpha <= 90 deg");
  require(p.workingDepth > 0, p.workingDepth, CuttingInput::WorkingDepth, "working depth D [m]", "D > 0 m");
  require(p.bulkDensity > 0, p.bulkDensity, CuttingInput::BulkDensity, "bulk density gamma [kg/m^3]",
          "gamma > 0 kg/m^3");
  require(p.soilCohesion >= 0, p.soilCohesion, CuttingInput::SoilCohesion, "soil cohesion c [Pa]", "c >= 0 Pa");
  require(p.internalFrictionDeg > 0 && p.internalFrictionDeg < 90, p.internalFrictionDeg,
          CuttingInput::InternalFriction, "internal friction angle phi [deg]", "0 < phi < 90 deg");
  require(p.soilToolFrictionDeg >= 0 && p.soilToolFrictionDeg < 90, p.soilToolFrictionDeg,
          CuttingInput::SoilToolFriction, "soil-tool friction angle delta [deg]", "0 <= delta < 90 deg");
  require(p.toolSpeed >= 0, p.toolSpeed, CuttingInput::ToolSpeed, "tool speed v [m/s]", "v >= 0 m/s");
  require(p.soilToolAdhesion >= 0, p.soilToolAdhesion, CuttingInput::SoilToolAdhesion,
          "soil-tool adhesion c_a [Pa]", "c_a >= 0 Pa");
  require(p.surcharge >= 0, p.surcharge, CuttingInput::Surcharge, "surcharge q [Pa]", "q >= 0 Pa");
  // A wedge needs some beta > 0 with alpha + delta + beta + phi < 180 deg, otherwise Delta <= 0 for every beta.
  const double angleSum = p.rakeAngleDeg + p.soilToolFrictionDeg + p.internalFrictionDeg;
  require(angleSum < 180, angleSum, CuttingInput::AngleSum,
          "alpha + delta + phi [deg] (rake + soil-tool friction + internal friction)",
          "alpha + delta + phi < 180 deg, so that a failure plane with alpha + delta + beta + phi < 180 deg exists");
}

WedgeAngles wedgeAngles(const CuttingProblem& p) {
  return {toRadians(p.rakeAngleDeg), toRadians(p.soilToolFrictionDeg), toRadians(p.internalFrictionDeg)};
}

double maxFailureAngle(const WedgeAngles& a) { return kPi - a.rake - a.soilToolFriction - a.internalFriction; }

double wedgeDelta(const WedgeAngles& a, double failureAngle) {
  const double bladeForceInclination = a.rake + a.soilToolFriction;  // alpha + delta
  return std::cos(bladeForceInclination) +
         std::sin(bladeForceInclination) * cot(failureAngle + a.internalFriction);
}

EarthmovingTerms wideBladeFactors(const WedgeAngles& a, double failureAngle) {
  const double delta = wedgeDelta(a, failureAngle);
  const double cotRake = cot(a.rake);
  const double cotFailure = cot(failureAngle);
  const double cotShear = cot(failureAngle + a.internalFriction);
  const double surfaceLengthPerDepth = cotRake + cotFailure;  // wedge top surface / D
  EarthmovingTerms n{};
  n.weight = surfaceLengthPerDepth / (2.0 * delta);
  n.cohesion = (1.0 + cotFailure * cotShear) / delta;
  // (tan b + cot(b+phi)) / [Delta (1 + tan b cot a)] multiplied through by cos b, so beta = 90 deg is regular.
  n.inertia = (std::sin(failureAngle) + std::cos(failureAngle) * cotShear) * std::sin(a.rake) /
              (delta * std::sin(a.rake + failureAngle));
  n.adhesion = (1.0 - cotRake * cotShear) / delta;
  n.surcharge = surfaceLengthPerDepth / delta;
  return n;
}

double crescentRadius(double rakeAngle, double failureAngle, double workingDepth) {
  return workingDepth * (cot(rakeAngle) + cot(failureAngle));
}

double crescentHalfAngle(double rakeAngle, double failureAngle) {
  // A failure plane leaning back over the cutting edge (beta >= 90 deg) outcrops behind it: the plan circle then
  // never reaches the cutting-edge line and there is no crescent.
  if (!(cot(failureAngle) > 0)) return 0.0;
  return std::acos(cot(rakeAngle) / (cot(rakeAngle) + cot(failureAngle)));
}

EarthmovingTerms narrowBladeFactors(const WedgeAngles& a, double failureAngle, double workingDepth,
                                    double toolWidth) {
  EarthmovingTerms n = wideBladeFactors(a, failureAngle);
  // (r/w) sin rho': both crescents' effective width for loads on the failure surface and the soil surface.
  const double sideSpread = crescentRadius(a.rake, failureAngle, workingDepth) *
                            std::sin(crescentHalfAngle(a.rake, failureAngle)) / toolWidth;
  n.weight *= 1.0 + (2.0 / 3.0) * sideSpread;  // weight acts at the crescent volume's centroid, r/3 from the apex
  n.cohesion *= 1.0 + sideSpread;
  n.inertia *= 1.0 + sideSpread;  // momentum flux crosses the failure surface, like cohesion
  n.surcharge *= 1.0 + sideSpread;
  // Adhesion acts on the blade face only, which the crescents do not touch: N_ca keeps its 2-D value.
  return n;
}

EarthmovingTerms bladeFactors(ToolModel model, const WedgeAngles& a, double failureAngle, double workingDepth,
                              double toolWidth) {
  return model == ToolModel::Narrow ? narrowBladeFactors(a, failureAngle, workingDepth, toolWidth)
                                    : wideBladeFactors(a, failureAngle);
}

double cuttingForce(const CuttingProblem& p, const EarthmovingTerms& n) {
  const double depth = p.workingDepth;
  return p.toolWidth * (p.bulkDensity * kGravity * depth * depth * n.weight + p.soilCohesion * depth * n.cohesion +
                        p.bulkDensity * p.toolSpeed * p.toolSpeed * depth * n.inertia +
                        p.soilToolAdhesion * depth * n.adhesion + p.surcharge * depth * n.surcharge);
}

CuttingSolution solveCutting(const CuttingProblem& p, ToolModel model, FailureAngleRule rule) {
  validate(p);
  const WedgeAngles angles = wedgeAngles(p);
  const double upper = maxFailureAngle(angles);
  const auto factorsAt = [&](double failureAngle) {
    return bladeFactors(model, angles, failureAngle, p.workingDepth, p.toolWidth);
  };

  EarthmovingTerms failureAngle{};
  if (rule == FailureAngleRule::MinimumCuttingForce) {
    const double beta =
        minimiseOverFailureAngle([&](double b) { return cuttingForce(p, factorsAt(b)); }, upper);
    for (TermMember term : kAllTerms) failureAngle.*term = beta;
  } else {
    for (TermMember term : kChartTerms)
      failureAngle.*term = minimiseOverFailureAngle([&](double b) { return factorsAt(b).*term; }, upper);
    // N_ca alone can fall all the way to beta -> 0, which is no failure mechanism; adhesion acts with cohesion,
    // so it takes N_c's angle.
    failureAngle.adhesion = failureAngle.cohesion;
  }

  CuttingSolution s{};
  for (TermMember term : kAllTerms) {
    s.factors.*term = factorsAt(failureAngle.*term).*term;
    s.failureAngleDeg.*term = toDegrees(failureAngle.*term);
  }
  s.cuttingForce = cuttingForce(p, s.factors);
  // The adhesion force on the blade face (length D / sin alpha) acts down the face in addition to P.
  const double adhesionForce = p.soilToolAdhesion * p.workingDepth / std::sin(angles.rake) * p.toolWidth;
  const double bladeForceInclination = angles.rake + angles.soilToolFriction;
  s.draughtForce = s.cuttingForce * std::sin(bladeForceInclination) + adhesionForce * std::cos(angles.rake);
  s.verticalForce = s.cuttingForce * std::cos(bladeForceInclination) - adhesionForce * std::sin(angles.rake);
  return s;
}

}  // namespace soiluee
