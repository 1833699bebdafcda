// SPDX-License-Identifier: GPL-2.0-or-later
//
// The parallel bond advanced many bonds at a time, in SIMD lanes: a host's list of bonds whose
// state is kept field by field (structure of arrays), advanced in batches by the one-bond step of
// parallel_bond_kernel.h (stepIntactBond, bondHolds), and the run-time choice of the widest SIMD
// instructions. Plain C++11 with no LIGGGHTS dependency, like the
// kernel; the LIGGGHTS adapter runs its bonds through it (src_extension/README.md, "How the bonds
// are run").
#ifndef SOILBOND_PARALLEL_BOND_BATCH_H
#define SOILBOND_PARALLEL_BOND_BATCH_H

#include <cstddef>

#include "parallel_bond_kernel.h"

#if defined(__GNUC__) && !defined(__clang__)
#define SOILBOND_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define SOILBOND_INDEPENDENT_ITERATIONS
#endif

namespace soilbond {

// The state of a host's list of bonds, field by field (SIMD lanes load and store consecutive bonds
// at once): value f of bond k at values[f * stride + k]. The status is the host's to keep.
enum BondStateField : int {
  kFieldReferenceDistance = 0,
  kFieldNormal = 1,  // 1..3
  kFieldNormalForce = 4,
  kFieldShearForce = 5,  // 5..7
  kFieldTwistMoment = 8,
  kFieldBendingMoment = 9,  // 9..11
  kBondStateFieldCount = 12
};

struct BondStateArrays {
  double* values;  // kBondStateFieldCount rows of stride values
  size_t stride;

  // Bond k's state, as intact.
  SOILBOND_HOT_INLINE BondState load(size_t k) const {
    BondState s;
    s.status = BondStatus::Intact;
    s.referenceDistance = at(kFieldReferenceDistance, k);
    s.normal = vec3(kFieldNormal, k);
    s.normalForce = at(kFieldNormalForce, k);
    s.shearForce = vec3(kFieldShearForce, k);
    s.twistMoment = at(kFieldTwistMoment, k);
    s.bendingMoment = vec3(kFieldBendingMoment, k);
    return s;
  }

  // All but the status.
  SOILBOND_HOT_INLINE void store(size_t k, const BondState& s) const {
    at(kFieldReferenceDistance, k) = s.referenceDistance;
    setVec3(kFieldNormal, k, s.normal);
    at(kFieldNormalForce, k) = s.normalForce;
    setVec3(kFieldShearForce, k, s.shearForce);
    at(kFieldTwistMoment, k) = s.twistMoment;
    setVec3(kFieldBendingMoment, k, s.bendingMoment);
  }

 private:
  double& at(int field, size_t k) const { return values[field * stride + k]; }
  Vec3 vec3(int field, size_t k) const {
    const Vec3 v = {at(field, k), at(field + 1, k), at(field + 2, k)};
    return v;
  }
  void setVec3(int field, size_t k, const Vec3& v) const {
    at(field, k) = v.x;
    at(field + 1, k) = v.y;
    at(field + 2, k) = v.z;
  }
};

// Up to kCapacity consecutive bonds of a list at once. The host sets each lane's particles and
// parameters (setLane, lane = bond − first), then advance steps bonds first..first+count−1 and
// writes their new state into the list in place. For an intact bond, a lane that holds() gives the
// loads to apply; any other lane its loads() and margins() for bondHolds (with BondStateArrays::load),
// which breaks the bond or reports a non-finite input. A bond broken since the list was made takes
// a lane too: its results and the state written for it mean nothing (the host skips it and drops
// its state). The lanes run stepIntactBond side by side in SIMD registers: the same operations as
// advanceBond, so the same bits.
class BondBatch {
 public:
  enum : int { kCapacity = 32 };

  void setLane(int lane, const ParticleKinematics& a, const ParticleKinematics& b, const BondParameters& params,
               double strengthFactor) {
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
  }

  template <bool kBending, bool kTwisting>
  SOILBOND_HOT_INLINE void advance(const BondStateArrays& states, size_t first, int count, double dt) {
    // Each lane reads and writes only its own bond's state and its own lane of the batch.
    SOILBOND_INDEPENDENT_ITERATIONS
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
      BondState s = states.load(first + lane);
      BondLoads loads;
      detail::BondStepMargins m;
      detail::stepIntactBond<kBending, kTwisting>(s, params, geometry, dt, vec3(kPositionA, lane), vec3(kPositionB, lane),
                                                  vec3(kVelocityA, lane), vec3(kVelocityB, lane), vec3(kOmegaA, lane),
                                                  vec3(kOmegaB, lane), radiusA, radiusB,
                                                  field[kStrengthFactor][lane], loads, m);
      states.store(first + lane, s);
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

  // The loads of a lane whose bond holds.
  const double& forceOnA(int lane, int d) const { return field[kForceOnA + d][lane]; }
  const double& torqueOnA(int lane, int d) const { return field[kTorqueOnA + d][lane]; }
  const double& torqueOnB(int lane, int d) const { return field[kTorqueOnB + d][lane]; }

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
    kForceOnA, kTorqueOnA = kForceOnA + 3, kTorqueOnB = kTorqueOnA + 3,
    kNormalMargin = kTorqueOnB + 3, kShearMargin, kBendingSq, kShearSq, kHolds, kDistanceSq, kFieldCount
  };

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

  double field[kFieldCount][kCapacity];
};

// Advances a batch with the widest SIMD instructions the processor has. The variants differ only in
// how many lanes one instruction takes: compiled without fused multiply-adds (the build passes
// -ffp-contract=off, since AVX-512 has them), every variant gives the bits of advanceBond, so MPI
// ranks on different processors agree.
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
namespace detail {

template <bool kBending, bool kTwisting>
__attribute__((target("avx512f"))) void advanceBatchAvx512(BondBatch& batch, const BondStateArrays& states, size_t first,
                                                           int count, double dt) {
  batch.advance<kBending, kTwisting>(states, first, count, dt);
}

template <bool kBending, bool kTwisting>
__attribute__((target("avx2"))) void advanceBatchAvx2(BondBatch& batch, const BondStateArrays& states, size_t first,
                                                      int count, double dt) {
  batch.advance<kBending, kTwisting>(states, first, count, dt);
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
inline void advanceBondBatch(BondBatch& batch, const BondStateArrays& states, size_t first, int count, double dt) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  switch (detail::processorSimdWidth()) {
    case detail::SimdWidth::Avx512: detail::advanceBatchAvx512<kBending, kTwisting>(batch, states, first, count, dt); return;
    case detail::SimdWidth::Avx2: detail::advanceBatchAvx2<kBending, kTwisting>(batch, states, first, count, dt); return;
    case detail::SimdWidth::Sse2: break;
  }
#endif
  batch.advance<kBending, kTwisting>(states, first, count, dt);
}

}  // namespace soilbond

#endif  // SOILBOND_PARALLEL_BOND_BATCH_H
