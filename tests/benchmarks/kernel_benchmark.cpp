// SPDX-License-Identifier: GPL-2.0-or-later
// CPU time of the parallel-bond kernel alone (advanceBond, moments on), without LIGGGHTS: 50 000
// intact bonds between vibrating pairs, advanced 200 steps in a tight loop as the adapter's endPass
// does. Prints ns per bond and step (process CPU time, so another job on the machine disturbs it
// less than wall time). Usage: soil-kernel-benchmark [rounds]
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
  }
  return pairs;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  if (rounds < 1) {
    std::fprintf(stderr, "soil-kernel-benchmark: rounds must be >= 1\n");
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
    const std::clock_t start = std::clock();
    for (int step = 0; step < kSteps; step++)
      for (int k = 0; k < kBonds; k++) {
        for (int d = 0; d < 6; d++) pairs.position[6 * k + d] += pairs.velocity[6 * k + d] * kTimeStep;
        const soilbond::BondLoads loads = soilbond::advanceBond<true, true>(
            pairs.states[k], params, geometry, kTimeStep, kinematics(pairs, k, 0), kinematics(pairs, k, 1));
        checksum += loads.forceOnA.x + loads.torqueOnB.y;
      }
    const double seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
    best = seconds < best ? seconds : best;
    std::printf("round %d: %.1f ns per bond and step\n", round + 1, seconds / kBonds / kSteps * 1e9);
  }
  std::printf("fastest: %.1f ns per bond and step (checksum %.6g)\n", best / kBonds / kSteps * 1e9, checksum);
  return 0;
}
