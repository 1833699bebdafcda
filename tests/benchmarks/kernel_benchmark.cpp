// SPDX-License-Identifier: GPL-2.0-or-later
// CPU time of the parallel-bond kernel alone (advanceBond, moments on), without LIGGGHTS: 50 000
// intact bonds between vibrating pairs, advanced 200 steps in a tight loop as the adapter's endPass
// does. Prints ns per bond and step (process CPU time, so another job on the machine disturbs it
// less than wall time). With `scatter`, each bond has its own strength factor (normal, cov 0.3),
// read from memory as the adapter reads it from the contact history; without, the constant 1.
// Usage: soil-kernel-benchmark [rounds] [scatter]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include "parallel_bond_kernel.h"

namespace {

const int kBonds = 50000;
const int kSteps = 200;
const double kRadius = 0.005;    // m
const double kTimeStep = 1e-5;  // s

struct Pairs {
  std::vector<double> position, velocity, spin;  // 6 per bond: A then B
  std::vector<soilbond::BondState> states;
  std::vector<double> strengthFactors;
};

soilbond::ParticleKinematics kinematics(Pairs& pairs, int bond, int particle) {
  const int at = 6 * bond + 3 * particle;
  const soilbond::ParticleKinematics k = {&pairs.position[at], &pairs.velocity[at], &pairs.spin[at], kRadius};
  return k;
}

Pairs makePairs() {
  Pairs pairs;
  pairs.position.assign(6 * kBonds, 0.0);
  pairs.velocity.resize(6 * kBonds);
  pairs.spin.resize(6 * kBonds);
  for (int k = 0; k < kBonds; k++) {
    double* b = &pairs.position[6 * k + 3];
    b[0] = 2 * kRadius;
    b[1] = 1e-4 * std::sin(k);
    b[2] = 1e-4 * std::cos(k);
    for (int d = 0; d < 6; d++) {
      pairs.velocity[6 * k + d] = 1e-3 * std::sin(7.0 * k + d);  // m/s
      pairs.spin[6 * k + d] = 0.1 * std::cos(3.0 * k + d);       // rad/s
    }
    pairs.states.push_back(soilbond::createBond(kinematics(pairs, k, 0), kinematics(pairs, k, 1)));
    const soilbond::StrengthScatterParameters scatter = {soilbond::StrengthScatter::Normal, 0.3, 0.0, 1};
    pairs.strengthFactors.push_back(soilbond::bondStrengthFactor(scatter, 2 * k + 1, 2 * k + 2));
  }
  return pairs;
}

// One round: every bond advanced kSteps times; returns the CPU time (s).
// Inlined into main, whose local parameters the stores into the pairs' arrays cannot alias (as
// they cannot alias the adapter's loop invariants).
template <bool kScatter>
SOILBOND_HOT_INLINE double advanceAll(Pairs& pairs, const soilbond::BondParameters& params,
                                      const soilbond::BondGeometry& geometry, double& checksum) {
  double sum = 0.0;
  const std::clock_t start = std::clock();
  for (int step = 0; step < kSteps; step++)
    for (int k = 0; k < kBonds; k++) {
      for (int d = 0; d < 6; d++) pairs.position[6 * k + d] += pairs.velocity[6 * k + d] * kTimeStep;
      const double strengthFactor = kScatter ? pairs.strengthFactors[k] : 1.0;
      const soilbond::BondLoads loads =
          soilbond::advanceBond<true, true>(pairs.states[k], params, geometry, kTimeStep, kinematics(pairs, k, 0),
                                            kinematics(pairs, k, 1), strengthFactor);
      sum += loads.forceOnA.x + loads.torqueOnB.y;
    }
  const double seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
  checksum += sum;
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  const bool scatter = argc > 2 && std::strcmp(argv[2], "scatter") == 0;
  if (rounds < 1 || (argc > 2 && !scatter) || argc > 3) {
    std::fprintf(stderr, "usage: soil-kernel-benchmark [rounds >= 1] [scatter]\n");
    return 2;
  }
  soilbond::BondParameters params = soilbond::BondParameters();
  params.bondRadiusMultiplier = 1.0;
  params.bondNormalStiffness = 1e7;  // Pa/m
  params.bondShearStiffness = 1e7;
  params.strength.bondNormalStrength = 1e9;  // Pa: nothing breaks
  params.strength.bondShearStrength = 1e9;
  const soilbond::BondGeometry geometry = soilbond::makeBondGeometry(1.0, kRadius, kRadius);
  Pairs pairs = makePairs();
  double best = 1e300, checksum = 0.0;
  for (int round = 0; round < rounds; round++) {
    const double seconds = scatter ? advanceAll<true>(pairs, params, geometry, checksum)
                                   : advanceAll<false>(pairs, params, geometry, checksum);
    best = seconds < best ? seconds : best;
    std::printf("round %d: %.1f ns per bond and step\n", round + 1, seconds / kBonds / kSteps * 1e9);
  }
  std::printf("fastest: %.1f ns per bond and step (checksum %.6g)\n", best / kBonds / kSteps * 1e9, checksum);
  return 0;
}
