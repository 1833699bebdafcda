// SPDX-License-Identifier: GPL-2.0-or-later
//
// Physics kernel of the Potyondy–Cundall (2004) parallel bond between two spherical soil particles,
// in plain C++11 with no LIGGGHTS dependency, so that the LIGGGHTS cohesion model, the unit tests and
// any other host share one implementation. Beside it, in the same namespace: the per-bond strength
// factors (parallel_bond_strength_scatter.h), the critical time step of a bonded pair
// (parallel_bond_critical_step.h) and the bond strengths from soil c and phi
// (parallel_bond_soil_rules.h).
//
// Conventions (SI units throughout):
// - A bonded pair is always passed in a fixed order: A = lower atom tag, B = higher. Every stored and
//   returned vector is expressed in that order, so two MPI ranks that hold the same pair compute the
//   same bits whichever particle each of them calls "i". A host that flips history vectors when its
//   own pair order changes must NOT do so for this state.
// - The bond normal n is the unit vector from A's centre to B's centre.
// - Stored forces and moments are those the bond exerts ON B; A receives their negatives.
// - The normal force F̄_n is COMPRESSION POSITIVE (as in Potyondy & Cundall): the force on B is
//   F̄_n·n + F̄_s, so a stretched bond has F̄_n < 0 and pulls B towards A.
// - Peak rim stresses: σ_max = −F̄_n/Ā + |M̄_s|·R̄/Ī (tension positive), τ_max = |F̄_s|/Ā + |M̄_n|·R̄/J̄.
#ifndef SOILBOND_PARALLEL_BOND_KERNEL_H
#define SOILBOND_PARALLEL_BOND_KERNEL_H

#include <algorithm>
#include <cmath>
#include <cstdint>

// The per-step path is inlined whole into the host; what runs once per bond stays out of it.
#if defined(__GNUC__)
#define SOILBOND_COLD __attribute__((noinline, cold))
#define SOILBOND_HOT_INLINE inline __attribute__((always_inline))
#else
#define SOILBOND_COLD
#define SOILBOND_HOT_INLINE inline
#endif

namespace soilbond {

const double kPi = 3.14159265358979323846;

struct Vec3 {
  double x, y, z;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) {
  Vec3 r = {a.x + b.x, a.y + b.y, a.z + b.z};
  return r;
}
inline Vec3 operator-(const Vec3& a, const Vec3& b) {
  Vec3 r = {a.x - b.x, a.y - b.y, a.z - b.z};
  return r;
}
inline Vec3 operator-(const Vec3& a) {
  Vec3 r = {-a.x, -a.y, -a.z};
  return r;
}
inline Vec3 operator*(const Vec3& a, double s) {
  Vec3 r = {a.x * s, a.y * s, a.z * s};
  return r;
}
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  Vec3 r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  return r;
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 loadVec3(const double* p) {
  Vec3 r = {p[0], p[1], p[2]};
  return r;
}
inline void storeVec3(const Vec3& v, double* p) {
  p[0] = v.x;
  p[1] = v.y;
  p[2] = v.z;
}

// ---------------------------------------------------------------------------------------------
// Geometry, parameters, state

// Cross-section of the cement disc between the two balls.
struct BondGeometry {
  double bondRadius;           // R̄ = R̄_m·min(r_A, r_B) (m)
  double bondArea;             // Ā = πR̄² (m²)
  double bondMomentOfInertia;  // Ī = πR̄⁴/4, about a diameter, for bending (m⁴)
  double bondPolarMoment;      // J̄ = πR̄⁴/2, about the bond axis, for twist (m⁴)
};

inline BondGeometry makeBondGeometry(double bondRadiusMultiplier, double radiusA, double radiusB) {
  const double radius = bondRadiusMultiplier * std::min(radiusA, radiusB);
  const double area = kPi * radius * radius;
  BondGeometry g = {radius, area, 0.25 * area * radius * radius, 0.5 * area * radius * radius};
  return g;
}

struct BondStrengths {
  double bondNormalStrength;  // σ̄_c, tensile strength of the rim (Pa)
  double bondShearStrength;   // c̄, shear strength at zero normal stress (Pa)
  double bondShearFriction;   // tan φ̄ (–): τ̄_c = c̄ + σ̄_compressive·tan φ̄; 0 for the plain bond
};

struct BondParameters {
  double bondRadiusMultiplier;  // R̄_m (–)
  double bondNormalStiffness;   // k̄_n, normal stiffness per area (Pa/m)
  double bondShearStiffness;    // k̄_s, shear stiffness per area (Pa/m)
  BondStrengths strength;
  bool bending;   // transmit bending moment (off: none is built up and it adds no stress)
  bool twisting;  // transmit twisting moment (off: likewise)
};

// Message for the first invalid parameter, or nullptr when all are valid.
inline const char* validateBondParameters(const BondParameters& p) {
  // Written as !(x > 0) so that NaN is rejected too.
  if (!(p.bondRadiusMultiplier > 0.0)) return "bondRadiusMultiplier must be > 0";
  if (!(p.bondNormalStiffness > 0.0)) return "bondNormalStiffness must be > 0 (Pa/m)";
  if (!(p.bondShearStiffness > 0.0)) return "bondShearStiffness must be > 0 (Pa/m)";
  if (!(p.strength.bondNormalStrength > 0.0)) return "bondNormalStrength must be > 0 (Pa)";
  if (!(p.strength.bondShearStrength > 0.0)) return "bondShearStrength must be > 0 (Pa)";
  if (!(p.strength.bondShearFriction >= 0.0)) return "bond shear friction coefficient must be >= 0";
  return nullptr;
}

// Largest increase of centre distance d − d0 an intact bond can have (m): there the axial stress
// alone reaches the normal strength, and bending only adds to it (times the bond's strength factor,
// see bondStrengthFactor). The LIGGGHTS adapter widens the pairs' neighbour reach by it, capped; a
// bond stretched beyond the reach meets the adapter's run-time guard, not the kernel.
inline double maxIntactStretch(const BondParameters& p) {
  return p.strength.bondNormalStrength / p.bondNormalStiffness;
}

enum class BondStatus { NoBond = 0, Intact = 1, Broken = 2 };

// Reach: broken by the host because the pair was about to leave its neighbour reach (on request).
enum class BreakMode { None = 0, Tension, Shear, Bending, Twist, Reach };

inline const char* breakModeName(BreakMode mode) {
  switch (mode) {
    case BreakMode::Tension: return "tension";
    case BreakMode::Shear: return "shear";
    case BreakMode::Bending: return "bending";
    case BreakMode::Twist: return "twist";
    case BreakMode::Reach: return "reach";
    case BreakMode::None: break;
  }
  return "none";
}

// Position of each field in the host's per-pair history (an array of doubles). A host that
// zero-initialises its history gets status 0 = NoBond.
enum BondHistoryIndex {
  kHistoryStatus = 0,             // BondStatus as a double: 0 no bond, 1 intact, 2 broken
  kHistoryReferenceDistance = 1,  // d0, centre distance at creation (m)
  kHistoryNormal = 2,             // 2..4: n at the last update (–), carries the stored vectors along
  kHistoryNormalForce = 5,        // F̄_n (N), compression positive
  kHistoryShearForce = 6,         // 6..8: F̄_s on B (N), global frame, ⟂ n
  kHistoryTwistMoment = 9,        // M̄_n (N·m): twisting moment on B is M̄_n·n
  kHistoryBendingMoment = 10,     // 10..12: M̄_s on B (N·m), global frame, ⟂ n
  kHistoryEnd = 13
};

struct BondState {
  // An enumerator, not a static data member, so that even C++11 code may bind it to a reference.
  enum : int { kHistorySize = kHistoryEnd };

  BondStatus status;
  double referenceDistance;
  Vec3 normal;
  double normalForce;
  Vec3 shearForce;
  double twistMoment;
  Vec3 bendingMoment;

  static BondState fromHistory(const double* h) {
    BondState s;
    s.status = static_cast<BondStatus>(static_cast<int>(h[kHistoryStatus]));
    s.referenceDistance = h[kHistoryReferenceDistance];
    s.normal = loadVec3(h + kHistoryNormal);
    s.normalForce = h[kHistoryNormalForce];
    s.shearForce = loadVec3(h + kHistoryShearForce);
    s.twistMoment = h[kHistoryTwistMoment];
    s.bendingMoment = loadVec3(h + kHistoryBendingMoment);
    return s;
  }

  void toHistory(double* h) const {
    h[kHistoryStatus] = static_cast<double>(static_cast<int>(status));
    h[kHistoryReferenceDistance] = referenceDistance;
    storeVec3(normal, h + kHistoryNormal);
    h[kHistoryNormalForce] = normalForce;
    storeVec3(shearForce, h + kHistoryShearForce);
    h[kHistoryTwistMoment] = twistMoment;
    storeVec3(bendingMoment, h + kHistoryBendingMoment);
  }
};

// One particle's kinematics, pointing at the host's arrays (no copy). With velocity Verlet the
// velocities are those of the half step that moved the positions, so velocity·dt is the motion.
struct ParticleKinematics {
  const double* position;         // centre (m)
  const double* velocity;         // (m/s)
  const double* angularVelocity;  // (rad/s)
  double radius;                  // (m)
};

// A new intact bond with zero force and moment, at the current centre distance. Apply only to a
// pair whose status is NoBond: a broken bond never re-forms.
inline BondState createBond(const ParticleKinematics& a, const ParticleKinematics& b) {
  const Vec3 centreLine = loadVec3(b.position) - loadVec3(a.position);
  const double distance = norm(centreLine);
  BondState s = BondState();
  s.status = BondStatus::Intact;
  s.referenceDistance = distance;
  s.normal = centreLine * (1.0 / distance);
  return s;
}

// Marks the bond broken and clears its loads.
inline void breakBond(BondState& s) {
  s = BondState();
  s.status = BondStatus::Broken;
}

// ---------------------------------------------------------------------------------------------
// One time step

struct BondLoads {
  Vec3 forceOnA;           // (N); the force on B is −forceOnA
  Vec3 torqueOnA;          // about A's centre (N·m)
  Vec3 torqueOnB;          // about B's centre (N·m)
  double maxNormalStress;  // σ_max (Pa), tension positive (see advanceBond for when it is set)
  double maxShearStress;   // τ_max (Pa)
  BreakMode breakMode;     // None unless the bond broke in this step (then all loads are zero)
  bool nonFinite;          // a position, velocity or stored load was NaN or infinite: nothing applied
};

// The four peak-stress terms of a bond's stored loads (Pa): axial −F̄_n/Ā (tension positive),
// bending |M̄_s|R̄/Ī, shear |F̄_s|/Ā, twist |M̄_n|R̄/J̄.
struct RimStresses {
  double axial, bending, shear, twist;
};

inline RimStresses rimStresses(const BondState& s, const BondGeometry& g) {
  const double inverseArea = 1.0 / g.bondArea;
  RimStresses r = {-s.normalForce * inverseArea, norm(s.bendingMoment) * g.bondRadius / g.bondMomentOfInertia,
                   norm(s.shearForce) * inverseArea, std::fabs(s.twistMoment) * g.bondRadius / g.bondPolarMoment};
  return r;
}

namespace detail {

// Rotation that carries a vector lying in the old bond plane into the new one: the smallest rotation
// turning the old normal into the new (two reflections, exact, no square root), then a spin about the
// new normal by the particles' mean spin. The spin uses tan(angle/2) ≈ angle/2, which keeps the
// rotation exactly orthogonal (error of the angle O(angle³)).
struct BondPlaneTransport {
  Vec3 swingAxis;     // n_old + n
  double swingScale;  // 1 / (1 + n_old·n); the normal turns far less than 90° in a step
  Vec3 normal;
  double cosSpin, sinSpin;

  SOILBOND_HOT_INLINE BondPlaneTransport(const Vec3& oldNormal, const Vec3& newNormal, double spinAngle) {
    // Component by component: a whole-struct copy here keeps a loop over bonds from vectorising.
    swingAxis.x = oldNormal.x + newNormal.x;
    swingAxis.y = oldNormal.y + newNormal.y;
    swingAxis.z = oldNormal.z + newNormal.z;
    normal.x = newNormal.x;
    normal.y = newNormal.y;
    normal.z = newNormal.z;
    const double t = 0.5 * spinAngle;
    const double swingDenominator = 1.0 + dot(oldNormal, newNormal);
    const double spinDenominator = 1.0 + t * t;
    // One division serves both denominators: it is the slow operation here.
    const double inverseProduct = 1.0 / (swingDenominator * spinDenominator);
    swingScale = spinDenominator * inverseProduct;
    const double spinScale = swingDenominator * inverseProduct;
    cosSpin = (1.0 - t * t) * spinScale;
    sinSpin = 2.0 * t * spinScale;
  }

  SOILBOND_HOT_INLINE Vec3 apply(const Vec3& v) const {
    const Vec3 swung = v - swingAxis * (dot(v, normal) * swingScale);
    return swung * cosSpin + cross(normal, swung) * sinSpin;
  }
};

// Which mode broke a bond, given which of the two criteria failed: where both did, the larger
// stress/strength ratio governs (compared without dividing); within a criterion, the larger term.
inline BreakMode classifyBreak(bool normalFails, bool shearFails, const RimStresses& r, double normalStrength,
                               double shearStrength) {
  const double normalStress = r.axial + r.bending;
  const double tangentialStress = r.shear + r.twist;
  const bool normalGoverns =
      normalFails && (!shearFails || normalStress * shearStrength >= tangentialStress * normalStrength);
  if (normalGoverns) return r.axial >= r.bending ? BreakMode::Tension : BreakMode::Bending;
  return r.shear >= r.twist ? BreakMode::Shear : BreakMode::Twist;
}

// Out of the hot path: a bond breaks once in its life.
SOILBOND_COLD inline void breakWithStresses(BondState& state, const BondGeometry& geometry, bool normalFails,
                                            bool shearFails, double normalStrength, double shearStrength,
                                            BondLoads& loads) {
  const RimStresses r = rimStresses(state, geometry);
  loads.maxNormalStress = r.axial + r.bending;
  loads.maxShearStress = r.shear + r.twist;
  loads.breakMode = classifyBreak(normalFails, shearFails, r, normalStrength, shearStrength);
  breakBond(state);
}

}  // namespace detail

namespace detail {

// The two sides of each strength criterion after a step (derivation: src_extension/README.md, "Break
// test without division").
struct BondStepMargins {
  double normalMargin;  // X = (f·σ̄_c·Ā + F̄_n)·R̄ (N·m)
  double shearMargin;   // Y = f·c̄·ĀR̄ + max(0, F̄_n)·R̄·tan φ̄ − 2|M̄_n| (N·m)
  double bendingSq;     // 16|M̄_s|² (N²·m²)
  double shearSq;       // |F̄_s|²·R̄² (N²·m²)
};

// One step of an intact bond with no branch in it: the advanced state, the loads the bond applies if
// it holds, and its strength margins, which bondHolds tests. Straight-line code, so that a loop over
// bonds (BondBatch) runs it in SIMD lanes with the same operations, and so the same bits, as one bond.
template <bool kBending, bool kTwisting>
SOILBOND_HOT_INLINE void stepIntactBond(BondState& state, const BondParameters& params, const BondGeometry& geometry,
                                        double dt, const Vec3& positionA, const Vec3& positionB,
                                        const Vec3& velocityA, const Vec3& velocityB, const Vec3& omegaA,
                                        const Vec3& omegaB, double radiusA, double radiusB, double strengthFactor,
                                        BondLoads& loads, BondStepMargins& margins) {
  const Vec3 centreLine = positionB - positionA;
  const double distance = norm(centreLine);
  const Vec3 normal = centreLine * (1.0 / distance);
  // Lever arms of the contact point: armA = (d + r_A − r_B)/2 from A, armB = d − armA from B.
  const double halfRadiusDifference = 0.5 * (radiusA - radiusB);
  const double halfDistance = 0.5 * distance;
  const double armA = halfDistance + halfRadiusDifference;
  const double armB = halfDistance - halfRadiusDifference;

  // The velocities belong to the middle of the step, so the spin terms use the mid-step normal:
  // then a rigidly moving pair has no contact-point motion to second order.
  const Vec3 midNormal = (state.normal + normal) * 0.5;
  const Vec3 spinSum = omegaA + omegaB;
  const BondPlaneTransport transport(state.normal, normal, 0.5 * dt * dot(spinSum, midNormal));

  // Spin part of the contact-point velocity of B relative to A is −(armA·ω_A + armB·ω_B)×n; it is
  // written in sums and differences of the two balls so that swapping A and B negates it bit for
  // bit, even where the compiler fuses multiply-adds.
  const Vec3 spinVelocity =
      cross(spinSum, midNormal) * halfDistance + cross(omegaA - omegaB, midNormal) * halfRadiusDifference;
  const Vec3 contactVelocity = (velocityB - velocityA) - spinVelocity;
  const Vec3 shearVelocity = contactVelocity - normal * dot(contactVelocity, normal);
  const double shearSpring = params.bondShearStiffness * geometry.bondArea;
  state.shearForce = transport.apply(state.shearForce) - shearVelocity * (shearSpring * dt);

  const Vec3 relativeRotation = (omegaB - omegaA) * dt;
  const double twistAngle = dot(relativeRotation, normal);
  if (kTwisting) state.twistMoment -= params.bondShearStiffness * geometry.bondPolarMoment * twistAngle;
  if (kBending) {
    const Vec3 bendingAngle = relativeRotation - normal * twistAngle;
    state.bendingMoment = transport.apply(state.bendingMoment) -
                          bendingAngle * (params.bondNormalStiffness * geometry.bondMomentOfInertia);
  }

  state.normal = normal;
  state.normalForce = -params.bondNormalStiffness * geometry.bondArea * (distance - state.referenceDistance);

  const BondStrengths& strength = params.strength;
  const double radius = geometry.bondRadius;
  const double areaRadius = geometry.bondArea * radius;
  margins.normalMargin = (strength.bondNormalStrength * strengthFactor * geometry.bondArea + state.normalForce) * radius;
  const double shearCapacity = strength.bondShearStrength * strengthFactor * areaRadius +
                               std::max(0.0, state.normalForce) * radius * strength.bondShearFriction;
  margins.shearMargin = kTwisting ? shearCapacity - 2.0 * std::fabs(state.twistMoment) : shearCapacity;
  margins.bendingSq = kBending ? 16.0 * dot(state.bendingMoment, state.bendingMoment) : 0.0;
  margins.shearSq = dot(state.shearForce, state.shearForce) * (radius * radius);

  loads.forceOnA = -(normal * state.normalForce + state.shearForce);
  // The shear force acts at the contact point; its lever arms are armA·n and −armB·n.
  const Vec3 shearLever = cross(normal, state.shearForce);
  const Vec3 moment = normal * state.twistMoment + state.bendingMoment;
  loads.torqueOnA = -(shearLever * armA) - moment;
  loads.torqueOnB = moment - shearLever * armB;
}

// NaN fails every comparison and an infinity reaches the sum: one test finds both.
SOILBOND_HOT_INLINE bool marginsFinite(const BondStepMargins& m) {
  return std::fabs(m.normalMargin) + std::fabs(m.shearMargin) + m.bendingSq + m.shearSq <= 1.7976931348623157e308;
}

// True if the margins of a step hold (finite, both criteria met); branch-free, so that BondBatch
// tests its lanes in SIMD registers. Equal to bondHolds' outcome.
SOILBOND_HOT_INLINE bool marginsHold(const BondStepMargins& m) {
  const bool finite = marginsFinite(m);
  const bool normalHolds = (m.normalMargin > 0.0) & (m.bendingSq < m.normalMargin * m.normalMargin);
  const bool shearHolds = (m.shearMargin > 0.0) & (m.shearSq < m.shearMargin * m.shearMargin);
  return finite & normalHolds & shearHolds;
}

}  // namespace detail

// The break test of a step (stepIntactBond's margins): true if the bond holds. Otherwise the loads
// are zeroed and either nonFinite is set (nothing is applied) or the bond is broken, with its peak
// stresses and mode in the loads. Either side ≤ 0 fails at once, else the squares compare.
SOILBOND_HOT_INLINE bool bondHolds(BondState& state, const BondStrengths& strength, const BondGeometry& geometry,
                                   double strengthFactor, const detail::BondStepMargins& m, BondLoads& loads) {
  if (detail::marginsHold(m)) return true;
  if (!detail::marginsFinite(m)) {
    loads = BondLoads();
    loads.nonFinite = true;
    return false;
  }
  const bool normalFails = m.normalMargin <= 0.0 || m.bendingSq >= m.normalMargin * m.normalMargin;
  const bool shearFails = m.shearMargin <= 0.0 || m.shearSq >= m.shearMargin * m.shearMargin;
  loads = BondLoads();
  const double compression = std::max(0.0, state.normalForce);
  const double cohesion = strength.bondShearStrength * strengthFactor;
  const double shearStrength = cohesion + compression / geometry.bondArea * strength.bondShearFriction;
  detail::breakWithStresses(state, geometry, normalFails, shearFails, strength.bondNormalStrength * strengthFactor,
                            shearStrength, loads);
  return false;
}

// Advances an intact bond by one time step dt (s) and returns its loads; a bond that is not intact
// is left alone and gives zero loads. kBending/kTwisting fix at compile time whether moments of
// that kind are transmitted, so "off" costs nothing. The peak stresses are returned only when the
// bond breaks (rimStresses() gives them for any state): the break test itself needs no square root
// and no division (see the derivation in src_extension/README.md, "Break test without division").
//
// Normal force from the change of centre distance (exact, no drift): F̄_n = −k̄_n·Ā·(d − d0).
// Shear force and moments are incremental, after carrying the stored vectors into the new plane:
//   ΔF̄_s = −k̄_s·Ā·ΔU_s,  ΔM̄_n = −k̄_s·J̄·Δθ_n,  ΔM̄_s = −k̄_n·Ī·Δθ_s,
// with ΔU the relative velocity of the contact point (B's material point minus A's) times dt and
// Δθ = (ω_B − ω_A)·dt, split into the n and shear-plane parts. The contact point lies on the centre
// line at the middle of the overlap (or gap): at distance (d + r_A − r_B)/2 from A's centre.
// strengthFactor is the bond's own factor on σ̄_c and c̄ (bondStrengthFactor); a host without
// scatter passes the constant 1, which the compiler folds away.
template <bool kBending, bool kTwisting>
SOILBOND_HOT_INLINE BondLoads advanceBond(BondState& state, const BondParameters& params, const BondGeometry& geometry, double dt,
                             const ParticleKinematics& a, const ParticleKinematics& b, double strengthFactor = 1.0) {
  BondLoads loads = BondLoads();
  if (state.status != BondStatus::Intact) return loads;
  detail::BondStepMargins margins;
  detail::stepIntactBond<kBending, kTwisting>(state, params, geometry, dt, loadVec3(a.position), loadVec3(b.position),
                                              loadVec3(a.velocity), loadVec3(b.velocity), loadVec3(a.angularVelocity),
                                              loadVec3(b.angularVelocity), a.radius, b.radius, strengthFactor, loads,
                                              margins);
  bondHolds(state, params.strength, geometry, strengthFactor, margins, loads);
  return loads;
}

// Same, with bending and twisting taken from params at run time (hoist this choice where it matters),
// and the peak stresses returned on every step, also while the bond holds.
inline BondLoads advanceBond(BondState& state, const BondParameters& params, const BondGeometry& geometry, double dt,
                             const ParticleKinematics& a, const ParticleKinematics& b, double strengthFactor = 1.0) {
  BondLoads loads;
  if (params.bending)
    loads = params.twisting ? advanceBond<true, true>(state, params, geometry, dt, a, b, strengthFactor)
                            : advanceBond<true, false>(state, params, geometry, dt, a, b, strengthFactor);
  else
    loads = params.twisting ? advanceBond<false, true>(state, params, geometry, dt, a, b, strengthFactor)
                            : advanceBond<false, false>(state, params, geometry, dt, a, b, strengthFactor);
  if (state.status == BondStatus::Intact && !loads.nonFinite) {
    const RimStresses r = rimStresses(state, geometry);
    loads.maxNormalStress = r.axial + r.bending;
    loads.maxShearStress = r.shear + r.twist;
  }
  return loads;
}

}  // namespace soilbond

#endif  // SOILBOND_PARALLEL_BOND_KERNEL_H
