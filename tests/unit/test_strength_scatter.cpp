// SPDX-License-Identifier: GPL-2.0-or-later
//
// Unit tests of the per-bond strength scatter (bondStrengthFactor): over 10^5 ID pairs the factors
// have the mean and spread of the requested distribution (truncated normal: its closed-form mean
// and standard deviation; Weibull: mean 1, the cov formula and the modulus from the log-moments),
// each within 5 standard errors of the sample statistic; the factor is symmetric in the two IDs
// and changes with the seed; the kernel breaks a bond at its factor times the strength; bad
// settings are rejected naming the setting.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bond_test_support.h"

namespace {

using namespace bondtest;
using soilbond::StrengthScatter;
using soilbond::StrengthScatterParameters;

constexpr int kPairs = 100000;
constexpr double kStandardErrors = 5.0;  // bound of every statistical check

StrengthScatterParameters normalScatter(double cov, long seed) {
  return StrengthScatterParameters{StrengthScatter::Normal, cov, 0.0, seed};
}

StrengthScatterParameters weibullScatter(double modulus, long seed) {
  return StrengthScatterParameters{StrengthScatter::Weibull, 0.0, modulus, seed};
}

// The pairs of a loose packing: every atom bonded to a few nearby IDs, as a lattice numbers them.
std::vector<double> drawFactors(const StrengthScatterParameters& s) {
  std::vector<double> factors;
  factors.reserve(kPairs);
  for (long k = 0; k < kPairs; ++k) {
    const long id = 1 + k / 4;
    const long offsets[] = {1, 2, 37, 1369};
    factors.push_back(soilbond::bondStrengthFactor(s, id, id + offsets[k % 4]));
  }
  return factors;
}

struct Moments {
  double mean, standardDeviation;
};

Moments moments(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  const double mean = sum / values.size();
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return Moments{mean, std::sqrt(squares / (values.size() - 1))};
}

double standardNormalDensity(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi); }
double standardNormalDistribution(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// f = 1 + cov z with z > α = −1/cov: E[z] = λ, Var[z] = 1 + αλ − λ², λ = φ(α)/(1 − Φ(α)).
Moments truncatedNormalMoments(double cov) {
  const double alpha = -1.0 / cov;
  const double lambda = standardNormalDensity(alpha) / (1.0 - standardNormalDistribution(alpha));
  return Moments{1.0 + cov * lambda, cov * std::sqrt(1.0 + alpha * lambda - lambda * lambda)};
}

// Relative standard error of a sample standard deviation, from the distribution's kurtosis κ:
// √((κ − 1)/(4N)).
double standardDeviationError(double kurtosis) { return std::sqrt((kurtosis - 1.0) / (4.0 * kPairs)); }

TEST(StrengthScatter, NoScatterIsExactlyOne) {
  const StrengthScatterParameters off = {StrengthScatter::None, 0.0, 0.0, 0};
  EXPECT_EQ(1.0, soilbond::bondStrengthFactor(off, 3, 7));
  EXPECT_EQ(1.0, soilbond::highStrengthFactor(off));
  EXPECT_EQ(nullptr, soilbond::validateStrengthScatter(off)) << "no seed is needed without scatter";
}

TEST(StrengthScatter, NormalHasTheTruncatedMeanAndSpread) {
  for (double cov : {0.1, 0.3, 0.5}) {
    const std::vector<double> factors = drawFactors(normalScatter(cov, 4711));
    const Moments measured = moments(factors);
    const Moments expected = truncatedNormalMoments(cov);
    EXPECT_NEAR(measured.mean, expected.mean, kStandardErrors * expected.standardDeviation / std::sqrt(kPairs))
        << "cov " << cov;
    // Kurtosis 3 (normal); the truncation at cov 0.5 lowers it a little, which only narrows the error.
    EXPECT_NEAR(measured.standardDeviation / expected.standardDeviation, 1.0,
                kStandardErrors * standardDeviationError(3.0))
        << "cov " << cov;
    double smallest = 1.0;
    for (double f : factors) smallest = std::min(smallest, f);
    EXPECT_GT(smallest, 0.0) << "cov " << cov << ": every factor positive";
  }
  // The documented effect of the truncation on the mean.
  EXPECT_NEAR(truncatedNormalMoments(0.3).mean, 1.00046, 1e-5);
  EXPECT_NEAR(truncatedNormalMoments(0.5).mean, 1.0276, 1e-4);
}

TEST(StrengthScatter, NormalIsNormalWithinOneStandardDeviation) {
  // At cov 0.1 the truncation (10 standard deviations away) is invisible: 68.27 % within ±cov.
  const std::vector<double> factors = drawFactors(normalScatter(0.1, 99));
  int within = 0;
  for (double f : factors) within += std::fabs(f - 1.0) < 0.1;
  const double p = 0.682689;
  EXPECT_NEAR(static_cast<double>(within) / kPairs, p, kStandardErrors * std::sqrt(p * (1 - p) / kPairs));
}

TEST(StrengthScatter, WeibullHasMeanOneAndItsModulus) {
  for (double m : {1.0, 3.0, 10.0}) {
    const std::vector<double> factors = drawFactors(weibullScatter(m, 12345));
    const double g1 = std::tgamma(1.0 + 1.0 / m), g2 = std::tgamma(1.0 + 2.0 / m);
    const double cov = std::sqrt(g2 / (g1 * g1) - 1.0);
    const Moments measured = moments(factors);
    EXPECT_NEAR(measured.mean, 1.0, kStandardErrors * cov / std::sqrt(kPairs)) << "m " << m;
    // Kurtosis of a Weibull: 9 at m = 1 (exponential), below 4 for m ≥ 3.
    EXPECT_NEAR(measured.standardDeviation / cov, 1.0, kStandardErrors * standardDeviationError(9.0)) << "m " << m;
    // ln f is a Gumbel variable: standard deviation π/(m√6), whatever the scale (kurtosis 5.4).
    std::vector<double> logs;
    for (double f : factors) logs.push_back(std::log(f));
    const double modulus = kPi / (std::sqrt(6.0) * moments(logs).standardDeviation);
    EXPECT_NEAR(modulus / m, 1.0, kStandardErrors * standardDeviationError(5.4)) << "m " << m;
  }
}

TEST(StrengthScatter, HighFactorIsExceededByFewBonds) {
  const double exceedance = 0.00135;
  for (const StrengthScatterParameters& s : {weibullScatter(1.0, 8), weibullScatter(5.0, 8)}) {
    const double high = soilbond::highStrengthFactor(s);
    int above = 0;
    for (double f : drawFactors(s)) above += f > high;
    EXPECT_NEAR(static_cast<double>(above) / kPairs, exceedance,
                kStandardErrors * std::sqrt(exceedance / kPairs))
        << "m " << s.weibullModulus;
  }
  EXPECT_DOUBLE_EQ(1.9, soilbond::highStrengthFactor(normalScatter(0.3, 1)));
}

TEST(StrengthScatter, SymmetricInTheTwoIds) {
  for (const StrengthScatterParameters& s : {normalScatter(0.3, 5), weibullScatter(2.0, 5)})
    for (long a = 1; a < 2000; a += 7)
      for (long b : {a + 1, a + 40, 2 * a + 1000}) EXPECT_EQ(soilbond::bondStrengthFactor(s, a, b),
                                                             soilbond::bondStrengthFactor(s, b, a));
}

TEST(StrengthScatter, SeedsAndPairsAreUncorrelated) {
  // Different seeds: different factors, with no correlation beyond sampling noise (5/√N); the same
  // holds between neighbouring pairs of one seed (1-2 and 2-3).
  const std::vector<double> first = drawFactors(normalScatter(0.3, 1));
  const std::vector<double> second = drawFactors(normalScatter(0.3, 2));
  const Moments m1 = moments(first), m2 = moments(second);
  double covariance = 0.0, neighbours = 0.0;
  int equal = 0;
  for (int k = 0; k < kPairs; ++k) {
    covariance += (first[k] - m1.mean) * (second[k] - m2.mean);
    equal += first[k] == second[k];
  }
  for (int k = 0; k + 4 < kPairs; k += 4) neighbours += (first[k] - m1.mean) * (first[k + 4] - m1.mean);
  const double correlation = covariance / (kPairs - 1) / (m1.standardDeviation * m2.standardDeviation);
  const double neighbourCorrelation = neighbours / (kPairs / 4 - 1) / (m1.standardDeviation * m1.standardDeviation);
  EXPECT_EQ(0, equal);
  EXPECT_LT(std::fabs(correlation), kStandardErrors / std::sqrt(kPairs));
  EXPECT_LT(std::fabs(neighbourCorrelation), kStandardErrors / std::sqrt(kPairs / 4));
}

TEST(StrengthScatter, SettingsOutsideTheirRangeAreNamed) {
  EXPECT_STREQ("strength_scatter_cov must be in (0, 0.5]", soilbond::validateStrengthScatter(normalScatter(0.51, 1)));
  EXPECT_STREQ("strength_scatter_cov must be in (0, 0.5]", soilbond::validateStrengthScatter(normalScatter(-0.1, 1)));
  EXPECT_STREQ("strength_scatter_cov must be in (0, 0.5]", soilbond::validateStrengthScatter(normalScatter(NAN, 1)));
  EXPECT_STREQ("strength_weibull_modulus must be >= 1", soilbond::validateStrengthScatter(weibullScatter(0.9, 1)));
  EXPECT_STREQ("strength_scatter_seed must be an integer in [1, 2147483647]",
               soilbond::validateStrengthScatter(weibullScatter(2.0, 0)));
  EXPECT_STREQ("strength_scatter_seed must be an integer in [1, 2147483647]",
               soilbond::validateStrengthScatter(normalScatter(0.2, 2147483648L)));
  EXPECT_EQ(nullptr, soilbond::validateStrengthScatter(normalScatter(0.5, 2147483647L)));
  EXPECT_EQ(nullptr, soilbond::validateStrengthScatter(weibullScatter(1.0, 1)));
}

// Ball B moved to centreB(step) (A held, no spin) until the bond breaks, with the given strength
// factor; returns the bond force of the last intact step and the loads at the break.
struct Drive {
  double lastIntactForce;
  BondLoads atBreak;
};

template <class Motion>
Drive driveUntilBreak(const BondParameters& params, double strengthFactor, Motion centreB) {
  Ball a = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, kBallRadius};
  Ball b = {{2.0 * kBallRadius, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, kBallRadius};
  const BondGeometry geometry = soilbond::makeBondGeometry(params.bondRadiusMultiplier, kBallRadius, kBallRadius);
  BondState state = soilbond::createBond(a.kinematics(), b.kinematics());
  Drive drive = {0.0, BondLoads()};
  for (int step = 1; step < 100000; ++step) {
    const Vec3 centre = centreB(step);
    soilbond::storeVec3((centre - b.centre()) * (1.0 / kTimeStep), b.velocity);
    soilbond::storeVec3(centre, b.position);
    const BondLoads loads = soilbond::advanceBond(state, params, geometry, kTimeStep, a.kinematics(), b.kinematics(),
                                                  strengthFactor);
    if (loads.breakMode != BreakMode::None) {
      drive.atBreak = loads;
      return drive;
    }
    drive.lastIntactForce = soilbond::norm(loads.forceOnA);
  }
  return drive;
}

// 20000 steps to the scattered break: the break load resolved to 5e-5 of it.
constexpr int kStepsToBreak = 20000;
constexpr double kBreakTolerance = 1e-4;

// One factor for both strengths: a pulled bond breaks at f·σ̄_c·Ā, a sheared one at f·c̄·Ā.
TEST(StrengthScatter, KernelBreaksAtTheFactorTimesEitherStrength) {
  const BondParameters params = soilBond(SoilStrengthRule::TensionCutoff);
  const double area = soilbond::makeBondGeometry(1.0, kBallRadius, kBallRadius).bondArea;
  for (double factor : {soilbond::bondStrengthFactor(normalScatter(0.3, 4711), 17, 18),
                        soilbond::bondStrengthFactor(weibullScatter(2.0, 4711), 17, 18)}) {
    ASSERT_GT(std::fabs(factor - 1.0), 0.01) << "a factor that tells itself apart from 1";
    const double tension = factor * params.strength.bondNormalStrength * area;
    const double stretchStep = tension / (params.bondNormalStiffness * area) / kStepsToBreak;
    const Drive pulled = driveUntilBreak(params, factor, [&](int k) {
      return vec(2.0 * kBallRadius + k * stretchStep, 0, 0);
    });
    EXPECT_EQ(BreakMode::Tension, pulled.atBreak.breakMode);
    EXPECT_LE(pulled.lastIntactForce, tension);
    EXPECT_NEAR(pulled.lastIntactForce / tension, 1.0, kBreakTolerance);
    EXPECT_NEAR(pulled.atBreak.maxNormalStress / (factor * params.strength.bondNormalStrength), 1.0,
                kBreakTolerance);

    const double shear = factor * params.strength.bondShearStrength * area;
    const double distance = 2.0 * kBallRadius;
    const double angleStep = shear / (params.bondShearStiffness * area) / distance / kStepsToBreak;
    const Drive sheared = driveUntilBreak(params, factor, [&](int k) {
      return slidePose(distance, k * angleStep).centreB;
    });
    EXPECT_EQ(BreakMode::Shear, sheared.atBreak.breakMode);
    EXPECT_NEAR(sheared.lastIntactForce / shear, 1.0, kBreakTolerance);
    EXPECT_NEAR(sheared.atBreak.maxShearStress / (factor * params.strength.bondShearStrength), 1.0,
                kBreakTolerance);
  }
}

// The Mohr–Coulomb friction is not scattered: τ̄_c = f·c̄ + σ̄_n·tan φ̄.
TEST(StrengthScatter, FrictionPartOfTheShearStrengthIsNotScattered) {
  const BondParameters params = soilBond(SoilStrengthRule::MohrCoulomb);
  const double factor = 0.6;
  // Compressed by 1 % of the ball radius, then slid round A at that distance.
  const double distance = 2.0 * kBallRadius - 0.01 * kBallRadius;
  const double compressiveStress = params.bondNormalStiffness * (2.0 * kBallRadius - distance);
  const double shearStrength = factor * params.strength.bondShearStrength + compressiveStress * params.strength.bondShearFriction;
  const double angleStep = shearStrength / params.bondShearStiffness / distance / kStepsToBreak;
  const Drive sheared = driveUntilBreak(params, factor, [&](int k) {
    return k == 1 ? vec(distance, 0, 0) : slidePose(distance, (k - 1) * angleStep).centreB;
  });
  EXPECT_EQ(BreakMode::Shear, sheared.atBreak.breakMode);
  EXPECT_NEAR(sheared.atBreak.maxShearStress / shearStrength, 1.0, kBreakTolerance);
}

}  // namespace
