// SPDX-License-Identifier: GPL-2.0-or-later
//
// Tests of the Universal Earthmoving Equation library against the check vector of calibration/uee/README.md, an independent force
// balance of the soil wedge, the plan-view geometry of the side crescents and the limits of the models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "universal_earthmoving.h"

namespace {

using soiluee::CuttingInput;
using soiluee::CuttingProblem;
using soiluee::EarthmovingTerms;
using soiluee::FailureAngleRule;
using soiluee::ToolModel;
using soiluee::WedgeAngles;

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

CuttingProblem coarseSoil() { return {0.1, 45.0, 0.15, 1600.0, 2000.0, 35.0, 23.0, 1.0}; }
CuttingProblem fineSoil() { return {0.1, 45.0, 0.15, 1300.0, 10000.0, 25.0, 17.0, 1.0}; }

// ---------------------------------------------------------------------------------------------------------------
// Independent free body of the 2-D wedge, per metre of blade width, built from its corners (x along travel, z up).

struct Vec2 {
  double x, z;
};
Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.z + b.z}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.z - b.z}; }
Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.z}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.z * b.z; }
double cross(Vec2 a, Vec2 b) { return a.x * b.z - a.z * b.x; }
double length(Vec2 a) { return std::sqrt(dot(a, a)); }
Vec2 unit(Vec2 a) { return (1.0 / length(a)) * a; }

// Unit normal of a face along `along`, turned to point at `inside`.
Vec2 inwardNormal(Vec2 along, Vec2 pointOnFace, Vec2 inside) {
  const Vec2 normal{-along.z, along.x};
  return dot(normal, inside - pointOnFace) > 0 ? normal : -1.0 * normal;
}

// Solves a*u + b*v = rhs for (u, v) by Cramer's rule.
std::pair<double, double> solve2x2(Vec2 a, Vec2 b, Vec2 rhs) {
  const double det = cross(a, b);
  return {cross(rhs, b) / det, cross(a, rhs) / det};
}

struct WedgeLoads {
  double unitWeight = 0;  // gamma g, N/m^3
  double massDensity = 0; // gamma for the inertia term, kg/m^3
  double toolSpeed = 0;   // m/s
  double cohesion = 0;    // Pa
  double adhesion = 0;    // Pa
  double surcharge = 0;   // Pa
};

struct WedgeBalance {
  double bladeForce;  // P: blade normal force plus soil-tool friction, N/m
  Vec2 totalBladeForceOnSoil;  // P plus adhesion, N/m
};

WedgeBalance solveWedgeBalance(double rake, double soilToolFriction, double internalFriction, double failureAngle,
                               double depth, const WedgeLoads& loads) {
  const Vec2 cuttingEdge{0, -depth};
  const Vec2 bladeTop{-depth / std::tan(rake), 0};
  const Vec2 outcrop{depth / std::tan(failureAngle), 0};
  const Vec2 centroid = (1.0 / 3.0) * (cuttingEdge + bladeTop + outcrop);

  const Vec2 upBlade = unit(bladeTop - cuttingEdge);
  const Vec2 upFailurePlane = unit(outcrop - cuttingEdge);
  const Vec2 bladeNormal = inwardNormal(upBlade, cuttingEdge, centroid);
  const Vec2 failureNormal = inwardNormal(upFailurePlane, cuttingEdge, centroid);

  // The soil slides up the blade and the wedge up the failure plane, so friction on the wedge points down both.
  const Vec2 bladeForceDirection =
      std::cos(soilToolFriction) * bladeNormal - std::sin(soilToolFriction) * upBlade;
  const Vec2 reactionDirection =
      std::cos(internalFriction) * failureNormal - std::sin(internalFriction) * upFailurePlane;

  const double area = 0.5 * std::abs(cross(bladeTop - cuttingEdge, outcrop - cuttingEdge));
  const Vec2 weight{0, -loads.unitWeight * area};
  const Vec2 surcharge{0, -loads.surcharge * length(outcrop - bladeTop)};
  const Vec2 cohesion = -loads.cohesion * length(outcrop - cuttingEdge) * upFailurePlane;
  const Vec2 adhesion = -loads.adhesion * length(bladeTop - cuttingEdge) * upBlade;

  // Soil at rest leaves along the failure plane with speed s: blade velocity + u (up the blade) = s (up the plane).
  const double soilSpeed = solve2x2(-1.0 * upBlade, upFailurePlane, Vec2{loads.toolSpeed, 0}).second;
  // Mass swept per second and metre of width is gamma v D; the wedge must supply its momentum gain.
  const Vec2 inertia = -(loads.massDensity * loads.toolSpeed * depth * soilSpeed) * upFailurePlane;

  const Vec2 knownForces = weight + surcharge + cohesion + adhesion + inertia;
  const double bladeForce = solve2x2(bladeForceDirection, reactionDirection, -1.0 * knownForces).first;
  return {bladeForce, bladeForce * bladeForceDirection + adhesion};
}

// ---------------------------------------------------------------------------------------------------------------

TEST(UniversalEarthmoving, WedgeFactorsAtFixedFailureAngle) {
  const WedgeAngles angles{radians(45), radians(23), radians(35)};
  const double beta = radians(30);
  const EarthmovingTerms n = soiluee::wideBladeFactors(angles, beta);
  EXPECT_NEAR(soiluee::wedgeDelta(angles, beta), 0.806960, 1e-6);
  EXPECT_NEAR(n.weight, 1.692805, 1e-6);
  EXPECT_NEAR(n.cohesion, 2.240098, 1e-6);
  EXPECT_NEAR(n.adhesion, 0.661362, 1e-6);
  EXPECT_NEAR(n.surcharge, 3.385611, 1e-6);
  EXPECT_NEAR(n.inertia, 0.819933, 1e-6);
}

TEST(UniversalEarthmoving, WideFactorsMatchIndependentWedgeEquilibrium) {
  const double depth = 0.2;
  int cases = 0;
  for (double rakeDeg : {10.0, 25.0, 45.0, 60.0, 75.0, 90.0})
    for (double deltaDeg : {0.0, 10.0, 23.0, 35.0})
      for (double phiDeg : {5.0, 20.0, 35.0, 50.0})
        for (double fraction : {0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95}) {
          const WedgeAngles angles{radians(rakeDeg), radians(deltaDeg), radians(phiDeg)};
          const double beta = fraction * soiluee::maxFailureAngle(angles);
          SCOPED_TRACE("alpha " + std::to_string(rakeDeg) + " delta " + std::to_string(deltaDeg) + " phi " +
                       std::to_string(phiDeg) + " beta/beta_max " + std::to_string(fraction));
          const EarthmovingTerms n = soiluee::wideBladeFactors(angles, beta);
          // Each N factor is the blade force of a wedge carrying only that load, divided by the load's scale.
          const auto forceWith = [&](const WedgeLoads& loads) {
            return solveWedgeBalance(angles.rake, angles.soilToolFriction, angles.internalFriction, beta, depth,
                                     loads)
                .bladeForce;
          };
          WedgeLoads weightOnly, cohesionOnly, inertiaOnly, adhesionOnly, surchargeOnly;
          weightOnly.unitWeight = 1.0;
          cohesionOnly.cohesion = 1.0;
          inertiaOnly.massDensity = 1.0;
          inertiaOnly.toolSpeed = 1.0;
          adhesionOnly.adhesion = 1.0;
          surchargeOnly.surcharge = 1.0;
          const double tolerance = 1e-9;
          EXPECT_NEAR(n.weight, forceWith(weightOnly) / (depth * depth), tolerance * std::abs(n.weight));
          EXPECT_NEAR(n.cohesion, forceWith(cohesionOnly) / depth, tolerance * std::abs(n.cohesion));
          EXPECT_NEAR(n.inertia, forceWith(inertiaOnly) / depth, tolerance * std::abs(n.inertia));
          EXPECT_NEAR(n.adhesion, forceWith(adhesionOnly) / depth, tolerance * (1 + std::abs(n.adhesion)));
          EXPECT_NEAR(n.surcharge, forceWith(surchargeOnly) / depth, tolerance * std::abs(n.surcharge));
          ++cases;
        }
  EXPECT_EQ(cases, 6 * 4 * 4 * 7);
}

TEST(UniversalEarthmoving, CuttingForceAndBladeForcesMatchWedgeEquilibriumWithAllLoads) {
  CuttingProblem problem = coarseSoil();
  problem.toolSpeed = 2.5;
  problem.soilToolAdhesion = 800.0;
  problem.surcharge = 1500.0;
  const soiluee::CuttingSolution s = soiluee::solveCutting(problem, ToolModel::Wide);
  const WedgeAngles angles = soiluee::wedgeAngles(problem);
  WedgeLoads loads;
  loads.unitWeight = problem.bulkDensity * soiluee::kGravity;
  loads.massDensity = problem.bulkDensity;
  loads.toolSpeed = problem.toolSpeed;
  loads.cohesion = problem.soilCohesion;
  loads.adhesion = problem.soilToolAdhesion;
  loads.surcharge = problem.surcharge;
  const WedgeBalance balance = solveWedgeBalance(angles.rake, angles.soilToolFriction, angles.internalFriction,
                                                 radians(s.failureAngleDeg.weight), problem.workingDepth, loads);
  const double width = problem.toolWidth;
  EXPECT_NEAR(s.cuttingForce, balance.bladeForce * width, 1e-9 * s.cuttingForce);
  EXPECT_NEAR(s.draughtForce, balance.totalBladeForceOnSoil.x * width, 1e-9 * s.draughtForce);
  EXPECT_NEAR(s.verticalForce, balance.totalBladeForceOnSoil.z * width, 1e-9 * s.draughtForce);
}

TEST(UniversalEarthmoving, DraughtAndVerticalAreComponentsOfCuttingForceWithoutAdhesion) {
  for (ToolModel model : {ToolModel::Narrow, ToolModel::Wide}) {
    const soiluee::CuttingSolution s = soiluee::solveCutting(coarseSoil(), model);
    EXPECT_NEAR(s.draughtForce, s.cuttingForce * std::sin(radians(45 + 23)), 1e-12 * s.cuttingForce);
    EXPECT_NEAR(s.verticalForce, s.cuttingForce * std::cos(radians(45 + 23)), 1e-12 * s.cuttingForce);
  }
}

std::vector<CuttingProblem> varietyOfProblems() {
  std::vector<CuttingProblem> problems = {coarseSoil(), fineSoil()};
  CuttingProblem steepBlade = fineSoil();
  steepBlade.rakeAngleDeg = 90;
  problems.push_back(steepBlade);
  CuttingProblem shallowSticky = coarseSoil();  // alpha + delta + phi < 90 deg: beta may exceed 90 deg
  shallowSticky.rakeAngleDeg = 20;
  shallowSticky.soilToolFrictionDeg = 5;
  shallowSticky.internalFrictionDeg = 10;
  shallowSticky.soilToolAdhesion = 3000;
  shallowSticky.surcharge = 500;
  shallowSticky.toolSpeed = 4;
  problems.push_back(shallowSticky);
  // Shallow narrow blades have two basins in P(beta): a smooth minimum near 60 deg and the cusp at 90 deg where
  // the crescents close; the cusp is lower at alpha = 20 deg, the smooth minimum at alpha = 25 deg.
  for (double rakeDeg : {20.0, 25.0}) {
    CuttingProblem twoBasins = coarseSoil();
    twoBasins.rakeAngleDeg = rakeDeg;
    problems.push_back(twoBasins);
  }
  CuttingProblem wideShallow = coarseSoil();
  wideShallow.toolWidth = 2.0;
  wideShallow.workingDepth = 0.05;
  problems.push_back(wideShallow);
  return problems;
}

// Smallest value of f on a fine grid of interior failure-plane angles.
double gridMinimum(const std::function<double(double)>& f, double maxAngle) {
  constexpr int kGridPoints = 20000;
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 1; i < kGridPoints; ++i) lowest = std::min(lowest, f(maxAngle * i / kGridPoints));
  return lowest;
}

TEST(UniversalEarthmoving, ChosenFailureAngleMinimisesCuttingForceOnAGrid) {
  for (const CuttingProblem& problem : varietyOfProblems())
    for (ToolModel model : {ToolModel::Narrow, ToolModel::Wide}) {
      const WedgeAngles angles = soiluee::wedgeAngles(problem);
      const auto forceAt = [&](double beta) {
        return soiluee::cuttingForce(
            problem, soiluee::bladeFactors(model, angles, beta, problem.workingDepth, problem.toolWidth));
      };
      const soiluee::CuttingSolution s = soiluee::solveCutting(problem, model);
      const double grid = gridMinimum(forceAt, soiluee::maxFailureAngle(angles));
      EXPECT_LE(s.cuttingForce, grid * (1 + 1e-12));
      // Near the cusp P changes like sqrt(beta - 90 deg), so the degree round trip costs ~1e-8 relative.
      EXPECT_NEAR(s.cuttingForce, forceAt(radians(s.failureAngleDeg.weight)), 1e-6 * s.cuttingForce);
    }
}

TEST(UniversalEarthmoving, ChartMinimaAreFactorMinimaAndBoundTheAdhesionFreeForceFromBelow) {
  using Member = double EarthmovingTerms::*;
  for (const CuttingProblem& problem : varietyOfProblems())
    for (ToolModel model : {ToolModel::Narrow, ToolModel::Wide}) {
      const WedgeAngles angles = soiluee::wedgeAngles(problem);
      const soiluee::CuttingSolution chart = soiluee::solveCutting(problem, model, FailureAngleRule::ChartMinima);
      for (Member term : {&EarthmovingTerms::weight, &EarthmovingTerms::cohesion, &EarthmovingTerms::inertia,
                          &EarthmovingTerms::surcharge}) {
        const double grid = gridMinimum(
            [&](double beta) {
              return soiluee::bladeFactors(model, angles, beta, problem.workingDepth, problem.toolWidth).*term;
            },
            soiluee::maxFailureAngle(angles));
        EXPECT_LE(chart.factors.*term, grid * (1 + 1e-12));
      }
      EXPECT_EQ(chart.failureAngleDeg.adhesion, chart.failureAngleDeg.cohesion);
      // Every minimised term is at most its value at beta*, so without adhesion (taken at N_c's angle, not
      // minimised) the chart force cannot exceed the total-force minimum.
      if (problem.soilToolAdhesion == 0) {
        const soiluee::CuttingSolution total = soiluee::solveCutting(problem, model);
        EXPECT_LE(chart.cuttingForce, total.cuttingForce * (1 + 1e-12));
      }
    }
}

TEST(UniversalEarthmoving, WideChartAnglesMatchClosedForms) {
  // N_c = cos(phi) / [sin(b) sin(a+d+b+phi)] is least where 2b + a + d + phi = 180 deg, and
  // N_a = sin(a) cos(phi) / [sin(a+d+b+phi) sin(a+b)] where 2b + 2a + d + phi = 180 deg.
  for (const CuttingProblem& problem : {coarseSoil(), fineSoil()}) {
    const soiluee::CuttingSolution chart =
        soiluee::solveCutting(problem, ToolModel::Wide, FailureAngleRule::ChartMinima);
    const double a = problem.rakeAngleDeg, d = problem.soilToolFrictionDeg, phi = problem.internalFrictionDeg;
    EXPECT_NEAR(chart.failureAngleDeg.cohesion, (180 - a - d - phi) / 2, 1e-5);
    EXPECT_NEAR(chart.failureAngleDeg.inertia, (180 - 2 * a - d - phi) / 2, 1e-5);
    EXPECT_NEAR(chart.failureAngleDeg.surcharge, chart.failureAngleDeg.weight, 1e-5);  // N_q = 2 N_gamma
  }
}

TEST(UniversalEarthmoving, ForcesGrowWithCohesionDensityAndSpeed) {
  using Field = double CuttingProblem::*;
  struct Sweep {
    Field field;
    std::vector<double> values;
  };
  const std::vector<Sweep> sweeps = {
      {&CuttingProblem::soilCohesion, {0, 500, 2000, 5000, 10000, 20000}},
      {&CuttingProblem::bulkDensity, {800, 1200, 1600, 2000, 2400}},
      {&CuttingProblem::toolSpeed, {0, 0.5, 1, 2, 5}},
  };
  for (ToolModel model : {ToolModel::Narrow, ToolModel::Wide})
    for (FailureAngleRule rule : {FailureAngleRule::MinimumCuttingForce, FailureAngleRule::ChartMinima})
      for (const CuttingProblem& base : {coarseSoil(), fineSoil()})
        for (const Sweep& sweep : sweeps) {
          CuttingProblem problem = base;
          double previousForce = -1, previousDraught = -1;
          for (double value : sweep.values) {
            problem.*sweep.field = value;
            const soiluee::CuttingSolution s = soiluee::solveCutting(problem, model, rule);
            EXPECT_GT(s.cuttingForce, previousForce) << "at value " << value;
            EXPECT_GT(s.draughtForce, previousDraught) << "at value " << value;
            previousForce = s.cuttingForce;
            previousDraught = s.draughtForce;
          }
        }
}

TEST(UniversalEarthmoving, NarrowModelTendsToWideModelAsWidthGrows) {
  for (const CuttingProblem& base : {coarseSoil(), fineSoil()}) {
    CuttingProblem problem = base;
    double previousDifference = std::numeric_limits<double>::infinity();
    for (double width : {0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5}) {
      problem.toolWidth = width;
      const double narrow = soiluee::solveCutting(problem, ToolModel::Narrow).cuttingForce;
      const double wide = soiluee::solveCutting(problem, ToolModel::Wide).cuttingForce;
      const double relativeDifference = (narrow - wide) / wide;
      EXPECT_GT(relativeDifference, 0) << "crescents only add soil to fail, at w = " << width;
      EXPECT_LT(relativeDifference, previousDifference) << "at w = " << width;
      previousDifference = relativeDifference;
    }
    EXPECT_LT(previousDifference, 1e-5);
    const double narrowAngle = soiluee::solveCutting(problem, ToolModel::Narrow).failureAngleDeg.weight;
    const double wideAngle = soiluee::solveCutting(problem, ToolModel::Wide).failureAngleDeg.weight;
    EXPECT_NEAR(narrowAngle, wideAngle, 0.01);
  }
}

TEST(UniversalEarthmoving, CrescentMeetsTheCuttingEdgeLineWherePlanGeometrySaysSo) {
  // Plan view, origin at the cutting edge: the crescent's circle of radius r is centred on the blade's top corner
  // (-D cot a, 0) and must pass through the central wedge's outcrop (D cot b, 0). Find by bisection where the arc
  // crosses the cutting-edge line x = 0 and compare the polar angle there with rho'.
  const double depth = 0.15;
  for (double rakeDeg : {15.0, 30.0, 45.0, 60.0, 80.0, 90.0})
    for (double betaDeg : {10.0, 25.0, 40.0, 60.0, 85.0}) {
      const double rake = radians(rakeDeg), beta = radians(betaDeg);
      const double r = soiluee::crescentRadius(rake, beta, depth);
      const Vec2 centre{-depth / std::tan(rake), 0};
      EXPECT_NEAR(length(Vec2{depth / std::tan(beta), 0} - centre), r, 1e-12);
      double lo = 0, hi = kPi / 2;  // polar angle from the direction of travel
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (centre.x + r * std::cos(mid) > 0 ? lo : hi) = mid;
      }
      EXPECT_NEAR(soiluee::crescentHalfAngle(rake, beta), 0.5 * (lo + hi), 1e-9)
          << "alpha " << rakeDeg << " beta " << betaDeg;
    }
}

TEST(UniversalEarthmoving, CrescentFactorsEqualASumOfElementalWedges) {
  // Each crescent is a fan of elemental wedges d(theta) wide at the arc, tapering to zero at the centre and acting
  // along their own direction theta; only cos(theta) of each adds to the draught. Loads on the failure and soil
  // surfaces see a mean width r/2 d(theta); the weight of a conical element (depth D at the apex, 0 at the arc)
  // sits at its centroid, r/3 d(theta).
  const double depth = 0.15, width = 0.1;
  const WedgeAngles angles{radians(45), radians(23), radians(35)};
  for (double betaDeg : {15.0, 30.0, 45.0, 60.0}) {
    const double beta = radians(betaDeg);
    const double r = soiluee::crescentRadius(angles.rake, beta, depth);
    const double halfAngle = soiluee::crescentHalfAngle(angles.rake, beta);
    constexpr int kSteps = 4000;
    // Radial position of an element's weight: its cross-section has height D (1 - s/r) at distance s.
    double heightIntegral = 0, momentIntegral = 0;
    for (int j = 0; j < kSteps; ++j) {
      const double s = (j + 0.5) * r / kSteps;
      heightIntegral += depth * (1 - s / r);
      momentIntegral += s * depth * (1 - s / r);
    }
    const double weightCentre = momentIntegral / heightIntegral;
    double surfaceWidth = 0, weightWidth = 0;  // summed over both crescents
    for (int i = 0; i < kSteps; ++i) {
      const double theta = (i + 0.5) * halfAngle / kSteps, dTheta = halfAngle / kSteps;
      surfaceWidth += 2 * (r / 2) * dTheta * std::cos(theta);
      weightWidth += 2 * weightCentre * dTheta * std::cos(theta);
    }
    const EarthmovingTerms wide = soiluee::wideBladeFactors(angles, beta);
    const EarthmovingTerms narrow = soiluee::narrowBladeFactors(angles, beta, depth, width);
    EXPECT_NEAR(narrow.cohesion / wide.cohesion, 1 + surfaceWidth / width, 1e-6);
    EXPECT_NEAR(narrow.inertia / wide.inertia, 1 + surfaceWidth / width, 1e-6);
    EXPECT_NEAR(narrow.surcharge / wide.surcharge, 1 + surfaceWidth / width, 1e-6);
    EXPECT_NEAR(narrow.weight / wide.weight, 1 + weightWidth / width, 1e-6);
    EXPECT_DOUBLE_EQ(narrow.adhesion, wide.adhesion);
  }
}

TEST(UniversalEarthmoving, NoCrescentWhenTheFailurePlaneLeansBackOverTheCuttingEdge) {
  const WedgeAngles angles{radians(20), radians(5), radians(10)};
  const double beta = radians(110);
  EXPECT_EQ(soiluee::crescentHalfAngle(angles.rake, beta), 0.0);
  const EarthmovingTerms wide = soiluee::wideBladeFactors(angles, beta);
  const EarthmovingTerms narrow = soiluee::narrowBladeFactors(angles, beta, 0.15, 0.1);
  EXPECT_DOUBLE_EQ(narrow.weight, wide.weight);
  EXPECT_DOUBLE_EQ(narrow.cohesion, wide.cohesion);
  // A vertical blade's crescents are quarter discs.
  EXPECT_NEAR(soiluee::crescentHalfAngle(radians(90), radians(30)), kPi / 2, 1e-12);
}

TEST(UniversalEarthmoving, InvalidInputsThrowNamingTheInput) {
  struct BadCase {
    std::string label;
    std::function<void(CuttingProblem&)> spoil;
    CuttingInput input;
    std::string mentioned;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<BadCase> cases = {
      {"zero width", [](CuttingProblem& p) { p.toolWidth = 0; }, CuttingInput::ToolWidth, "tool width"},
      {"infinite width", [&](CuttingProblem& p) { p.toolWidth = inf; }, CuttingInput::ToolWidth, "w > 0 m"},
      {"zero rake", [](CuttingProblem& p) { p.rakeAngleDeg = 0; }, CuttingInput::RakeAngle, "rake angle"},
      {"overhanging rake", [](CuttingProblem& p) { p.rakeAngleDeg = 95; }, CuttingInput::RakeAngle, "<= 90 deg"},
      {"negative depth", [](CuttingProblem& p) { p.workingDepth = -0.1; }, CuttingInput::WorkingDepth, "depth"},
      {"negative density", [](CuttingProblem& p) { p.bulkDensity = -1; }, CuttingInput::BulkDensity, "density"},
      {"NaN density", [&](CuttingProblem& p) { p.bulkDensity = nan; }, CuttingInput::BulkDensity, "kg/m^3"},
      {"negative cohesion", [](CuttingProblem& p) { p.soilCohesion = -5; }, CuttingInput::SoilCohesion, "cohesion"},
      {"zero phi", [](CuttingProblem& p) { p.internalFrictionDeg = 0; }, CuttingInput::InternalFriction, "phi"},
      {"phi 90", [](CuttingProblem& p) { p.internalFrictionDeg = 90; }, CuttingInput::InternalFriction, "< 90 deg"},
      {"negative delta", [](CuttingProblem& p) { p.soilToolFrictionDeg = -1; }, CuttingInput::SoilToolFriction,
       "delta"},
      {"negative speed", [](CuttingProblem& p) { p.toolSpeed = -1; }, CuttingInput::ToolSpeed, "speed"},
      {"negative adhesion", [](CuttingProblem& p) { p.soilToolAdhesion = -1; }, CuttingInput::SoilToolAdhesion,
       "adhesion"},
      {"negative surcharge", [](CuttingProblem& p) { p.surcharge = -1; }, CuttingInput::Surcharge, "surcharge"},
      {"no admissible failure plane",
       [](CuttingProblem& p) {
         p.rakeAngleDeg = 90;
         p.soilToolFrictionDeg = 45;
         p.internalFrictionDeg = 45;
       },
       CuttingInput::AngleSum, "alpha + delta + phi < 180 deg"},
  };
  for (const BadCase& bad : cases) {
    SCOPED_TRACE(bad.label);
    CuttingProblem problem = coarseSoil();
    bad.spoil(problem);
    try {
      soiluee::solveCutting(problem);
      ADD_FAILURE() << "no exception";
    } catch (const soiluee::InvalidCuttingInput& error) {
      EXPECT_EQ(error.input(), bad.input);
      EXPECT_NE(std::string(error.what()).find(bad.mentioned), std::string::npos) << error.what();
    }
    EXPECT_THROW(soiluee::validate(problem), std::invalid_argument);
  }
}

TEST(UniversalEarthmoving, BoundaryInputsAreAccepted) {
  CuttingProblem problem = coarseSoil();
  problem.rakeAngleDeg = 90;
  problem.soilToolFrictionDeg = 0;
  problem.soilCohesion = 0;
  problem.toolSpeed = 0;
  for (ToolModel model : {ToolModel::Narrow, ToolModel::Wide}) {
    const soiluee::CuttingSolution s = soiluee::solveCutting(problem, model);
    EXPECT_GT(s.cuttingForce, 0);
    EXPECT_TRUE(std::isfinite(s.draughtForce));
  }
}

}  // namespace
