// SPDX-License-Identifier: GPL-2.0-or-later
//
// The parallel bond advanced many bonds at a time, in SIMD lanes: a structure of arrays over the
// one-bond step of parallel_bond_kernel.h (stepIntactBond, bondHolds), and the run-time choice of
// the widest SIMD instructions. Plain C++11 with no LIGGGHTS dependency, like the kernel; the
// LIGGGHTS adapter runs its bonds through it (src_extension/README.md, "How the pair loop runs the
// bonds").
#ifndef SOILBOND_PARALLEL_BOND_BATCH_H
#define SOILBOND_PARALLEL_BOND_BATCH_H

#include "parallel_bond_kernel.h"

namespace soilbond {

// Up to kCapacity intact bonds at once, in structure-of-arrays form. The host fills lanes
// 0..count−1 (setLane) and calls advanceBondBatch; then a lane that holds() gives its state
// (storeIntactState) and loads, and any other lane its state(), loads() and margins() for
// bondHolds, which breaks the bond or reports a non-finite input. The lanes run stepIntactBond side
// by side in SIMD registers: the same operations as advanceBond, so the same bits.
class BondBatch {
 public:
  enum : int { kCapacity = 32 };

  void setLane(int lane, const ParticleKinematics& a, const ParticleKinematics& b, const BondParameters& params,
               const BondState& state, double strengthFactor) {
    setVec3(kPositionA, lane, a.position);
    setVec3(kPositionB, lane, b.position);
    setVec3(kVelocityA, lane, a.velocity);
    setVec3(kVelocityB, lane, b.velocity);
    setVec3(kOmegaA, lane, a.angularVelocity);
    setVec3(kOmegaB, lane, b.angularVelocity);
    field[kRadiusA][lane] = a.radius;
    field[kRadiusB][lane] = b.radius;
    field[kRadiusMultiplier][lane] = params.bondRadiusMultiplier;
    field[kNormalStiffness][lane] = params.bondNormalStiffness;
    field[kShearStiffness][lane] = params.bondShearStiffness;
    field[kNormalStrength][lane] = params.strength.bondNormalStrength;
    field[kShearStrength][lane] = params.strength.bondShearStrength;
    field[kShearFriction][lane] = params.strength.bondShearFriction;
    field[kStrengthFactor][lane] = strengthFactor;
    field[kReferenceDistance][lane] = state.referenceDistance;
    storeStepState(state, lane);
  }

  template <bool kBending, bool kTwisting>
  SOILBOND_HOT_INLINE void advance(int count, double dt) {
    for (int lane = 0; lane < count; lane++) {
      BondParameters params;
      params.bondRadiusMultiplier = field[kRadiusMultiplier][lane];
      params.bondNormalStiffness = field[kNormalStiffness][lane];
      params.bondShearStiffness = field[kShearStiffness][lane];
      params.strength.bondNormalStrength = field[kNormalStrength][lane];
      params.strength.bondShearStrength = field[kShearStrength][lane];
      params.strength.bondShearFriction = field[kShearFriction][lane];
      const double radiusA = field[kRadiusA][lane], radiusB = field[kRadiusB][lane];
      const BondGeometry geometry = makeBondGeometry(params.bondRadiusMultiplier, radiusA, radiusB);
      BondState s = state(lane);
      BondLoads loads;
      detail::BondStepMargins m;
      detail::stepIntactBond<kBending, kTwisting>(s, params, geometry, dt, vec3(kPositionA, lane), vec3(kPositionB, lane),
                                                  vec3(kVelocityA, lane), vec3(kVelocityB, lane), vec3(kOmegaA, lane),
                                                  vec3(kOmegaB, lane), radiusA, radiusB,
                                                  field[kStrengthFactor][lane], loads, m);
      storeStepState(s, lane);
      storeVec3(loads.forceOnA, kForceOnA, lane);
      storeVec3(loads.torqueOnA, kTorqueOnA, lane);
      storeVec3(loads.torqueOnB, kTorqueOnB, lane);
      field[kNormalMargin][lane] = m.normalMargin;
      field[kShearMargin][lane] = m.shearMargin;
      field[kBendingSq][lane] = m.bendingSq;
      field[kShearSq][lane] = m.shearSq;
      field[kHolds][lane] = detail::marginsHold(m) ? 1.0 : 0.0;
      const Vec3 centreLine = vec3(kPositionB, lane) - vec3(kPositionA, lane);
      field[kDistanceSq][lane] = dot(centreLine, centreLine);
    }
  }

  // The lane's bond holds after advance (else bondHolds gives the break or the non-finite input).
  bool holds(int lane) const { return field[kHolds][lane] != 0.0; }
  // Square of the lane's centre distance after advance (m²).
  double distanceSq(int lane) const { return field[kDistanceSq][lane]; }

  // Writes the lane's advanced state into a host history (BondState::toHistory's layout) of a bond
  // that holds.
  void storeIntactState(int lane, double* history) const {
    history[kHistoryStatus] = static_cast<double>(static_cast<int>(BondStatus::Intact));
    for (int k = 0; k < kHistoryEnd - kHistoryReferenceDistance; k++)
      history[kHistoryReferenceDistance + k] = field[kReferenceDistance + k][lane];
  }

  // The loads of a lane whose bond holds.
  const double& forceOnA(int lane, int d) const { return field[kForceOnA + d][lane]; }
  const double& torqueOnA(int lane, int d) const { return field[kTorqueOnA + d][lane]; }
  const double& torqueOnB(int lane, int d) const { return field[kTorqueOnB + d][lane]; }

  // The lane's state: as set, or advanced after advance (an intact bond until bondHolds says not).
  BondState state(int lane) const {
    BondState s;
    s.status = BondStatus::Intact;
    s.referenceDistance = field[kReferenceDistance][lane];
    s.normal = vec3(kNormal, lane);
    s.normalForce = field[kNormalForce][lane];
    s.shearForce = vec3(kShearForce, lane);
    s.twistMoment = field[kTwistMoment][lane];
    s.bendingMoment = vec3(kBendingMoment, lane);
    return s;
  }

  BondLoads loads(int lane) const {
    BondLoads l = BondLoads();
    l.forceOnA = vec3(kForceOnA, lane);
    l.torqueOnA = vec3(kTorqueOnA, lane);
    l.torqueOnB = vec3(kTorqueOnB, lane);
    return l;
  }

  detail::BondStepMargins margins(int lane) const {
    const detail::BondStepMargins m = {field[kNormalMargin][lane], field[kShearMargin][lane], field[kBendingSq][lane],
                                       field[kShearSq][lane]};
    return m;
  }

 private:
  enum Field {
    kPositionA = 0, kPositionB = 3, kVelocityA = 6, kVelocityB = 9, kOmegaA = 12, kOmegaB = 15,
    kRadiusA = 18, kRadiusB, kRadiusMultiplier, kNormalStiffness, kShearStiffness, kNormalStrength,
    kShearStrength, kShearFriction, kStrengthFactor,
    kReferenceDistance, kNormal, kNormalForce = kNormal + 3, kShearForce, kTwistMoment = kShearForce + 3,
    kBendingMoment, kForceOnA = kBendingMoment + 3, kTorqueOnA = kForceOnA + 3, kTorqueOnB = kTorqueOnA + 3,
    kNormalMargin = kTorqueOnB + 3, kShearMargin, kBendingSq, kShearSq, kHolds, kDistanceSq, kFieldCount
  };
  // The state fields follow the history's order, so storeIntactState copies them in one run.
  static_assert(kNormal - kReferenceDistance == kHistoryNormal - kHistoryReferenceDistance &&
                    kNormalForce - kReferenceDistance == kHistoryNormalForce - kHistoryReferenceDistance &&
                    kShearForce - kReferenceDistance == kHistoryShearForce - kHistoryReferenceDistance &&
                    kTwistMoment - kReferenceDistance == kHistoryTwistMoment - kHistoryReferenceDistance &&
                    kBendingMoment - kReferenceDistance == kHistoryBendingMoment - kHistoryReferenceDistance,
                "BondBatch's state fields in the history's order");

  Vec3 vec3(int first, int lane) const {
    const Vec3 v = {field[first][lane], field[first + 1][lane], field[first + 2][lane]};
    return v;
  }
  void setVec3(int first, int lane, const double* p) {
    for (int d = 0; d < 3; d++) field[first + d][lane] = p[d];
  }
  void storeVec3(const Vec3& v, int first, int lane) {
    field[first][lane] = v.x;
    field[first + 1][lane] = v.y;
    field[first + 2][lane] = v.z;
  }
  // The state fields a step changes (all but the reference distance).
  void storeStepState(const BondState& s, int lane) {
    storeVec3(s.normal, kNormal, lane);
    field[kNormalForce][lane] = s.normalForce;
    storeVec3(s.shearForce, kShearForce, lane);
    field[kTwistMoment][lane] = s.twistMoment;
    storeVec3(s.bendingMoment, kBendingMoment, lane);
  }

  double field[kFieldCount][kCapacity];
};

// Advances a batch with the widest SIMD instructions the processor has. The variants differ only in
// how many lanes one instruction takes: compiled without fused multiply-adds (the build passes
// -ffp-contract=off, since AVX-512 has them), every variant gives the bits of advanceBond, so MPI
// ranks on different processors agree.
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
namespace detail {

template <bool kBending, bool kTwisting>
__attribute__((target("avx512f"))) void advanceBatchAvx512(BondBatch& batch, int count, double dt) {
  batch.advance<kBending, kTwisting>(count, dt);
}

template <bool kBending, bool kTwisting>
__attribute__((target("avx2"))) void advanceBatchAvx2(BondBatch& batch, int count, double dt) {
  batch.advance<kBending, kTwisting>(count, dt);
}

enum class SimdWidth { Sse2, Avx2, Avx512 };

inline SimdWidth processorSimdWidth() {
  static const SimdWidth width = __builtin_cpu_supports("avx512f") ? SimdWidth::Avx512
                                 : __builtin_cpu_supports("avx2")  ? SimdWidth::Avx2
                                                                    : SimdWidth::Sse2;
  return width;
}

}  // namespace detail
#endif

template <bool kBending, bool kTwisting>
inline void advanceBondBatch(BondBatch& batch, int count, double dt) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  switch (detail::processorSimdWidth()) {
    case detail::SimdWidth::Avx512: detail::advanceBatchAvx512<kBending, kTwisting>(batch, count, dt); return;
    case detail::SimdWidth::Avx2: detail::advanceBatchAvx2<kBending, kTwisting>(batch, count, dt); return;
    case detail::SimdWidth::Sse2: break;
  }
#endif
  batch.advance<kBending, kTwisting>(count, dt);
}

}  // namespace soilbond

#endif  // SOILBOND_PARALLEL_BOND_BATCH_H
