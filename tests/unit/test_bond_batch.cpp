// SPDX-License-Identifier: GPL-2.0-or-later
//
// BondBatch, the SIMD path of the LIGGGHTS adapter, against advanceBond, the one-bond path: the
// same bits for every bond and step (state, loads, break mode and peak stresses), for each moment
// setting and for each SIMD width this processor runs, with bonds that hold, break in each mode and
// meet a non-finite input, in full and partial batches of a list whose broken bonds keep their
// lanes, as the adapter runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "bond_test_support.h"
#include "parallel_bond_batch.h"

namespace {

using namespace bondtest;
using soilbond::BondBatch;

// 45 bonds: one full batch of 32 and a partial one of 13.
const int kBonds = 45;
const int kSteps = 300;
const int kNaNBond = 2, kNaNStep = 100;  // a bond that still holds then

struct Pairs {
  std::vector<Ball> a, b;
  std::vector<BondParameters> params;
  std::vector<double> strengthFactor;
};

// Deterministic numbers in [-1, 1].
double wiggle(int bond, int k) { return std::sin(12.9898 * bond + 78.233 * k); }

// Pairs of unequal balls, bonded at a small gap or overlap, with stiffnesses, strengths and strength
// factors that differ bond by bond; the weakest break within the run, in tension, shear, bending or
// twist, as their motion makes them.
Pairs makePairs() {
  Pairs pairs;
  for (int k = 0; k < kBonds; k++) {
    const double radiusA = kBallRadius * (1.0 + 0.2 * wiggle(k, 0));
    const double radiusB = kBallRadius * (1.0 + 0.2 * wiggle(k, 1));
    const double distance = (radiusA + radiusB) * (1.0 + 0.01 * wiggle(k, 2));
    const Vec3 direction = {wiggle(k, 3), wiggle(k, 4), 1.5};
    const Vec3 centreB = direction * (distance / soilbond::norm(direction));
    Ball a = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, radiusA};
    Ball b = {{centreB.x, centreB.y, centreB.z}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, radiusB};
    BondParameters p = soilBond(k % 3 == 0 ? SoilStrengthRule::MohrCoulomb : SoilStrengthRule::TensionCutoff);
    p.bondRadiusMultiplier = 0.5 + 0.1 * (k % 5);
    p.bondNormalStiffness *= 1.0 + 0.5 * wiggle(k, 5);
    p.bondShearStiffness *= 1.0 + 0.5 * wiggle(k, 6);
    const double weakening = k % 4 == 0 ? 0.005 : 1.0;  // every fourth bond breaks early
    p.strength.bondNormalStrength *= weakening;
    p.strength.bondShearStrength *= weakening;
    pairs.a.push_back(a);
    pairs.b.push_back(b);
    pairs.params.push_back(p);
    pairs.strengthFactor.push_back(1.0 + 0.3 * wiggle(k, 7));
  }
  return pairs;
}

// The k-th bond's balls at step `step`: each moves and spins with its own frequencies, and the
// bond pulls apart, slides and turns slowly, so that stresses build up over the run.
void move(Pairs& pairs, int k, int step) {
  Ball* balls[2] = {&pairs.a[k], &pairs.b[k]};
  for (int side = 0; side < 2; side++) {
    Ball& ball = *balls[side];
    for (int d = 0; d < 3; d++) {
      const int key = 10 * side + d;
      const double speed = 2e-3 * wiggle(k, key) + (side == 1 ? 1e-3 * wiggle(k, key + 3) * step / kSteps : 0.0);
      ball.velocity[d] = speed * std::cos(0.05 * step * (1.0 + wiggle(k, key + 5)));
      ball.position[d] += ball.velocity[d] * kTimeStep;
      ball.angularVelocity[d] = 0.5 * wiggle(k, key + 7) * (1.0 + step / 100.0);
    }
  }
}

bool sameBits(double x, double y) { return std::memcmp(&x, &y, sizeof(double)) == 0; }

void expectSameVec3(const Vec3& expected, const Vec3& actual, const std::string& what) {
  EXPECT_TRUE(sameBits(expected.x, actual.x) && sameBits(expected.y, actual.y) && sameBits(expected.z, actual.z))
      << what << ": (" << expected.x << ", " << expected.y << ", " << expected.z << ") against (" << actual.x
      << ", " << actual.y << ", " << actual.z << ")";
}

typedef std::function<void(BondBatch&, const soilbond::BondStateArrays&, size_t, int, double)> BatchAdvance;

// Runs every bond through kSteps steps twice, one bond at a time and in batches as the adapter
// does, and compares each step's results bit for bit. Returns how many bonds broke, how many steps
// met a non-finite input (bond kNaNBond gets a NaN spin at step kNaNStep) and the break modes seen
// (bit 1 << mode).
template <bool kBending, bool kTwisting>
void compareBatchWithOneBond(const BatchAdvance& advance, int& broken, int& nonFinite, int& modesSeen) {
  Pairs one = makePairs(), batched = makePairs();
  std::vector<BondState> oneStates;
  std::vector<double> stateValues(soilbond::kBondStateFieldCount * kBonds);
  const soilbond::BondStateArrays states = {&stateValues[0], static_cast<size_t>(kBonds)};
  std::vector<bool> intact(kBonds, true);
  for (int k = 0; k < kBonds; k++) {
    oneStates.push_back(soilbond::createBond(one.a[k].kinematics(), one.b[k].kinematics()));
    states.store(k, oneStates.back());
  }
  BondBatch batch;
  broken = nonFinite = modesSeen = 0;
  for (int step = 0; step < kSteps; step++) {
    for (int k = 0; k < kBonds; k++) {
      move(one, k, step);
      move(batched, k, step);
      if (k == kNaNBond && step == kNaNStep) one.a[k].angularVelocity[1] = batched.a[k].angularVelocity[1] = NAN;
    }
    for (int first = 0; first < kBonds; first += BondBatch::kCapacity) {
      const int count = std::min(kBonds - first, static_cast<int>(BondBatch::kCapacity));
      for (int lane = 0; lane < count; lane++) {
        const int k = first + lane;
        batch.setLane(lane, batched.a[k].kinematics(), batched.b[k].kinematics(), batched.params[k],
                      batched.strengthFactor[k]);
      }
      advance(batch, states, first, count, kTimeStep);
      for (int lane = 0; lane < count; lane++) {
        const int k = first + lane;
        if (!intact[k]) continue;  // its lane's results mean nothing
        const BondParameters& p = batched.params[k];
        const BondGeometry geometry = soilbond::makeBondGeometry(p.bondRadiusMultiplier, batched.a[k].radius,
                                                                 batched.b[k].radius);
        const BondLoads expected = soilbond::advanceBond<kBending, kTwisting>(
            oneStates[k], one.params[k], geometry, kTimeStep, one.a[k].kinematics(), one.b[k].kinematics(),
            one.strengthFactor[k]);
        const std::string where = "bond " + std::to_string(k) + ", step " + std::to_string(step);
        BondState state = states.load(k);
        BondLoads loads = batch.loads(lane);
        const bool holds = batch.holds(lane);
        EXPECT_EQ(holds, soilbond::bondHolds(state, p.strength, geometry, batched.strengthFactor[k],
                                             batch.margins(lane), loads))
            << where << ": holds() and bondHolds agree";
        if (!holds) {
          intact[k] = false;
          EXPECT_EQ(static_cast<int>(expected.breakMode), static_cast<int>(loads.breakMode)) << where;
          EXPECT_EQ(expected.nonFinite, loads.nonFinite) << where;
          EXPECT_TRUE(sameBits(expected.maxNormalStress, loads.maxNormalStress)) << where;
          EXPECT_TRUE(sameBits(expected.maxShearStress, loads.maxShearStress)) << where;
          broken += loads.breakMode != BreakMode::None;
          modesSeen |= 1 << static_cast<int>(loads.breakMode);
          nonFinite += loads.nonFinite;
          // As the adapter would: a non-finite input stops the run; here the bond leaves the test.
          if (loads.nonFinite) oneStates[k].status = BondStatus::Broken;
        }
        expectSameVec3(expected.forceOnA, loads.forceOnA, where + ", force on A");
        expectSameVec3(expected.torqueOnA, loads.torqueOnA, where + ", torque on A");
        expectSameVec3(expected.torqueOnB, loads.torqueOnB, where + ", torque on B");
        if (loads.nonFinite) continue;
        std::vector<double> expectedHistory(BondState::kHistorySize), history(BondState::kHistorySize);
        oneStates[k].toHistory(&expectedHistory[0]);
        state.toHistory(&history[0]);
        for (int h = 0; h < BondState::kHistorySize; h++)
          EXPECT_TRUE(sameBits(expectedHistory[h], history[h])) << where << ", history value " << h;
      }
    }
  }
}

// Each SIMD variant this processor runs, the dispatcher, and the portable loop.
template <bool kBending, bool kTwisting>
std::vector<std::pair<std::string, BatchAdvance> > variants() {
  std::vector<std::pair<std::string, BatchAdvance> > list;
  list.push_back(std::make_pair(std::string("portable"),
                                BatchAdvance([](BondBatch& batch, const soilbond::BondStateArrays& states, size_t first,
                                                int count, double dt) {
                                  batch.advance<kBending, kTwisting>(states, first, count, dt);
                                })));
  list.push_back(std::make_pair(std::string("dispatched"), BatchAdvance(soilbond::advanceBondBatch<kBending, kTwisting>)));
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  if (__builtin_cpu_supports("avx2"))
    list.push_back(std::make_pair(std::string("avx2"),
                                  BatchAdvance(soilbond::detail::advanceBatchAvx2<kBending, kTwisting>)));
  if (__builtin_cpu_supports("avx512f"))
    list.push_back(std::make_pair(std::string("avx512f"),
                                  BatchAdvance(soilbond::detail::advanceBatchAvx512<kBending, kTwisting>)));
#endif
  return list;
}

template <bool kBending, bool kTwisting>
void checkEveryVariant() {
  for (const auto& variant : variants<kBending, kTwisting>()) {
    SCOPED_TRACE("SIMD variant " + variant.first);
    int broken = 0, nonFinite = 0, modesSeen = 0;
    compareBatchWithOneBond<kBending, kTwisting>(variant.second, broken, nonFinite, modesSeen);
    // The run must exercise the break path and the non-finite path, not only bonds that hold.
    EXPECT_GE(broken, 5) << "bonds broken in the run";
    EXPECT_EQ(1, nonFinite) << "the NaN spin is found once";
    const int required = 1 << static_cast<int>(BreakMode::Tension) |
                         (kBending ? 1 << static_cast<int>(BreakMode::Bending) : 0) |
                         (kTwisting ? 1 << static_cast<int>(BreakMode::Twist) : 0);
    EXPECT_EQ(required, modesSeen & required) << "tension and each moment's mode among the breaks";
  }
}

TEST(BondBatch, SameBitsAsOneBondWithBendingAndTwisting) { checkEveryVariant<true, true>(); }
TEST(BondBatch, SameBitsAsOneBondWithBendingOnly) { checkEveryVariant<true, false>(); }
TEST(BondBatch, SameBitsAsOneBondWithTwistingOnly) { checkEveryVariant<false, true>(); }
TEST(BondBatch, SameBitsAsOneBondWithoutMoments) { checkEveryVariant<false, false>(); }

}  // namespace
