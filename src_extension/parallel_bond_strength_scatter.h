// SPDX-License-Identifier: GPL-2.0-or-later
//
// Per-bond strength factors of the parallel bond (normal or Weibull scatter), a pure function of a
// seed and the two atom IDs; plain C++11, no LIGGGHTS dependency (parallel_bond_kernel.h).

#ifndef SOILBOND_PARALLEL_BOND_STRENGTH_SCATTER_H
#define SOILBOND_PARALLEL_BOND_STRENGTH_SCATTER_H

#include <cmath>
#include <cstdint>

#include "parallel_bond_kernel.h"

namespace soilbond {

// Per-bond strength scatter
//
// Each bond may carry a strength factor f that multiplies both its normal strength σ̄_c and the
// cohesion part c̄ of its shear strength (the Mohr–Coulomb friction tan φ̄ is not scattered). One
// factor for both, not two independent ones: the soil rules derive both strengths from the one
// cohesion c, so a weaker bond is weaker in both and keeps its type pair's σ̄_c/c̄. The factor is a
// pure function of the seed and the two atom IDs (smaller first), so every MPI rank draws the same
// value for a bond, and a bond created again (dormant bonds) gets the same value.
//   Normal(cov):  f = 1 + cov·z, z standard normal (Box–Muller), drawn again while f ≤ 0. The
//                 truncation raises the mean to 1 + cov·φ(1/cov)/Φ(1/cov) (φ, Φ the standard
//                 normal density and distribution): 1.00046 at cov 0.3, 1.0276 at cov 0.5.
//   Weibull(m):   f = (−ln u)^(1/m) / Γ(1 + 1/m), u uniform in (0, 1): mean exactly 1,
//                 cov = √(Γ(1 + 2/m)/Γ(1 + 1/m)² − 1), standard deviation of ln f = π/(m√6).

enum class StrengthScatter { None, Normal, Weibull };

struct StrengthScatterParameters {
  StrengthScatter distribution;
  double coefficientOfVariation;  // normal: 0 < cov ≤ 0.5 (–)
  double weibullModulus;          // Weibull: m ≥ 1 (–)
  long seed;                      // 1 ≤ seed ≤ 2147483647
};

// Message for the first invalid value (naming the setting), or nullptr when all are valid.
inline const char* validateStrengthScatter(const StrengthScatterParameters& s) {
  switch (s.distribution) {
    case StrengthScatter::None: return nullptr;
    case StrengthScatter::Normal:
      if (!(s.coefficientOfVariation > 0.0 && s.coefficientOfVariation <= 0.5))
        return "strength_scatter_cov must be in (0, 0.5]";
      break;
    case StrengthScatter::Weibull:
      if (!(s.weibullModulus >= 1.0)) return "strength_weibull_modulus must be >= 1";
      break;
  }
  if (!(s.seed >= 1 && s.seed <= 2147483647L))
    return "strength_scatter_seed must be an integer in [1, 2147483647]";
  return nullptr;
}

namespace detail {

// SplitMix64's output function (Steele, Lea & Flood 2014): a bijective mix of 64 bits.
inline std::uint64_t mixBits(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The k-th uniform number of a bond's stream, in (0, 1): 53 random bits, never 0 or 1 (logarithms).
inline double bondUniform(std::uint64_t bondKey, std::uint64_t k) {
  return (static_cast<double>(mixBits(bondKey + k) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

}  // namespace detail

// The bond's strength factor (–); 1 without scatter. idA, idB: the two atom IDs, in either order.
inline double bondStrengthFactor(const StrengthScatterParameters& s, long idA, long idB) {
  if (s.distribution == StrengthScatter::None) return 1.0;
  const std::uint64_t lower = static_cast<std::uint64_t>(std::min(idA, idB));
  const std::uint64_t upper = static_cast<std::uint64_t>(std::max(idA, idB));
  const std::uint64_t key =
      detail::mixBits(detail::mixBits(detail::mixBits(static_cast<std::uint64_t>(s.seed)) ^ lower) ^ upper);
  if (s.distribution == StrengthScatter::Weibull) {
    const double m = s.weibullModulus;
    return std::pow(-std::log(detail::bondUniform(key, 0)), 1.0 / m) / std::tgamma(1.0 + 1.0 / m);
  }
  for (std::uint64_t k = 0;; k += 2) {
    const double radius = std::sqrt(-2.0 * std::log(detail::bondUniform(key, k)));
    const double z = radius * std::cos(2.0 * kPi * detail::bondUniform(key, k + 1));
    const double factor = 1.0 + s.coefficientOfVariation * z;
    if (factor > 0.0) return factor;
  }
}

// A factor that all but 0.135 % of the bonds stay below (the normal's mean + 3 cov; the same
// exceedance for Weibull: exp(−(f·Γ(1 + 1/m))^m) = 0.00135): a host widens the neighbour reach of
// bonded pairs for bonds this strong (see maxIntactStretch).
inline double highStrengthFactor(const StrengthScatterParameters& s) {
  switch (s.distribution) {
    case StrengthScatter::Normal: return 1.0 + 3.0 * s.coefficientOfVariation;
    case StrengthScatter::Weibull:
      return std::pow(-std::log(0.00135), 1.0 / s.weibullModulus) / std::tgamma(1.0 + 1.0 / s.weibullModulus);
    case StrengthScatter::None: break;
  }
  return 1.0;
}

}  // namespace soilbond

#endif  // SOILBOND_PARALLEL_BOND_STRENGTH_SCATTER_H
