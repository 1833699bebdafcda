// SPDX-License-Identifier: GPL-2.0-or-later
// CPU time of the parallel-bond kernel alone, without LIGGGHTS: 50 000 intact bonds between
// vibrating pairs, advanced 200 steps, moments on. Two paths, each a round in turn: one bond at a
// time (advanceBond), and in batches as the adapter's endPass runs them (BondBatch: the particles
// gathered into the batch, the state read and written in place in a list kept field by field,
// advanced in SIMD lanes). Prints ns per bond and step for each (process CPU time, so another job
// on the machine disturbs it less than wall time); the line "fastest:" is the batch path. With
// `scatter`, each bond has its own strength factor (normal, cov 0.3), read from memory as the
// adapter reads it from its bond list; without, the constant 1.
// Usage: soil-kernel-benchmark [rounds] [scatter]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include "parallel_bond_batch.h"
#include "parallel_bond_strength_scatter.h"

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

// One round: every bond advanced kSteps times, one at a time; returns the CPU time (s).
// Inlined into main, whose local parameters the stores into the pairs' arrays cannot alias (as
// they cannot alias the adapter's loop invariants).
template <bool kScatter>
SOILBOND_HOT_INLINE double advanceOneByOne(Pairs& pairs, const soilbond::BondParameters& params,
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

// The same in batches, the state kept in history arrays as the adapter keeps it (nothing breaks).
// The same in batches, the state kept field by field in a list as the adapter keeps it (nothing
// breaks).
template <bool kScatter>
SOILBOND_HOT_INLINE double advanceInBatches(Pairs& pairs, const soilbond::BondStateArrays& states,
                                           const soilbond::BondParameters& params, soilbond::BondBatch& batch,
                                           double& checksum) {
  double sum = 0.0;
  const std::clock_t start = std::clock();
  for (int step = 0; step < kSteps; step++)
    for (int first = 0; first < kBonds; first += soilbond::BondBatch::kCapacity) {
      const int count = std::min(kBonds - first, static_cast<int>(soilbond::BondBatch::kCapacity));
      for (int lane = 0; lane < count; lane++) {
        const int k = first + lane;
        for (int d = 0; d < 6; d++) pairs.position[6 * k + d] += pairs.velocity[6 * k + d] * kTimeStep;
        batch.setLane(lane, kinematics(pairs, k, 0), kinematics(pairs, k, 1), params,
                      kScatter ? pairs.strengthFactors[k] : 1.0);
      }
      soilbond::advanceBondBatch<true, true>(batch, states, first, count, kTimeStep);
      for (int lane = 0; lane < count; lane++) sum += batch.forceOnA(lane, 0) + batch.torqueOnB(lane, 1);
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
  Pairs pairs = makePairs(), batched = makePairs();
  std::vector<double> stateValues(soilbond::kBondStateFieldCount * kBonds);
  const soilbond::BondStateArrays states = {&stateValues[0], static_cast<size_t>(kBonds)};
  for (int k = 0; k < kBonds; k++) states.store(k, batched.states[k]);
  static soilbond::BondBatch batch;
  double bestOne = 1e300, bestBatch = 1e300, checksumOne = 0.0, checksumBatch = 0.0;
  for (int round = 0; round < rounds; round++) {
    const double one = scatter ? advanceOneByOne<true>(pairs, params, geometry, checksumOne)
                               : advanceOneByOne<false>(pairs, params, geometry, checksumOne);
    const double batches = scatter ? advanceInBatches<true>(batched, states, params, batch, checksumBatch)
                                   : advanceInBatches<false>(batched, states, params, batch, checksumBatch);
    bestOne = one < bestOne ? one : bestOne;
    bestBatch = batches < bestBatch ? batches : bestBatch;
    std::printf("round %d: %.1f ns per bond and step one by one, %.1f in batches\n", round + 1,
                one / kBonds / kSteps * 1e9, batches / kBonds / kSteps * 1e9);
  }
  // The two paths give the same bits, so the same checksums.
  if (checksumOne != checksumBatch) {
    std::fprintf(stderr, "soil-kernel-benchmark: the batch path differs from advanceBond (%.17g, %.17g)\n",
                 checksumOne, checksumBatch);
    return 1;
  }
  std::printf("one by one: %.1f ns per bond and step\n", bestOne / kBonds / kSteps * 1e9);
  std::printf("fastest: %.1f ns per bond and step (in batches, the adapter's path; checksum %.6g)\n",
              bestBatch / kBonds / kSteps * 1e9, checksumBatch);
  return 0;
}
