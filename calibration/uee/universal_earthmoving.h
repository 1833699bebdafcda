// SPDX-License-Identifier: GPL-2.0-or-later
//
// Universal Earthmoving Equation (UEE) for a blade cutting soil:
//   P = w (gamma g D^2 N_gamma + c D N_c + gamma v^2 D N_a + c_a D N_ca + q D N_q)
// with the 2-D wedge of a wide blade (McKyes 1985, Soil Cutting and Tillage, Elsevier) and the narrow-blade
// model with side crescents (McKyes & Ali 1977, J. Terramechanics 14:43). No LIGGGHTS dependency.
// See README.md beside this file for the equations and the derivation of the crescent geometry.
#pragma once

#include <stdexcept>
#include <string>

namespace soiluee {

inline constexpr double kGravity = 9.81;  // m/s^2, standard gravity, as the decks' default

// Wide: plane-strain wedge, no side effects. Narrow: central wedge plus two side crescents.
enum class ToolModel { Narrow, Wide };

// MinimumCuttingForce: one failure-plane angle beta, the one that minimises P (McKyes' rule).
// ChartMinima: each N factor at its own minimising beta, as read off design charts (a lower bound on P).
enum class FailureAngleRule { MinimumCuttingForce, ChartMinima };

// One soil-cutting case, in SI units; angles in degrees as users quote them.
struct CuttingProblem {
  double toolWidth;               // w, m
  double rakeAngleDeg;            // alpha, blade face from the horizontal, degrees
  double workingDepth;            // D, m
  double bulkDensity;             // gamma, kg/m^3
  double soilCohesion;            // c, Pa
  double internalFrictionDeg;     // phi, degrees
  double soilToolFrictionDeg;     // delta, degrees
  double toolSpeed;               // v, m/s
  double soilToolAdhesion = 0.0;  // c_a, Pa
  double surcharge = 0.0;         // q, pressure on the soil surface ahead of the blade, Pa
};

// The inputs a validation error can name; AngleSum is the combination alpha + delta + phi.
enum class CuttingInput {
  ToolWidth,
  RakeAngle,
  WorkingDepth,
  BulkDensity,
  SoilCohesion,
  InternalFriction,
  SoilToolFriction,
  ToolSpeed,
  SoilToolAdhesion,
  Surcharge,
  AngleSum,
};

// Thrown for input outside the model's valid range; the message names the input and the range.
class InvalidCuttingInput : public std::invalid_argument {
 public:
  InvalidCuttingInput(CuttingInput input, const std::string& message);
  CuttingInput input() const noexcept { return input_; }

 private:
  CuttingInput input_;
};

// Throws InvalidCuttingInput unless every input is finite and inside its valid range.
void validate(const CuttingProblem& problem);

// Wedge angles in radians.
struct WedgeAngles {
  double rake;              // alpha
  double soilToolFriction;  // delta
  double internalFriction;  // phi
};

WedgeAngles wedgeAngles(const CuttingProblem& problem);

// One value per UEE term: weight (N_gamma), cohesion (N_c), inertia (N_a), adhesion (N_ca), surcharge (N_q).
struct EarthmovingTerms {
  double weight;
  double cohesion;
  double inertia;
  double adhesion;
  double surcharge;
};

// Upper end of the admissible failure-plane angles, pi - alpha - delta - phi (radians); beta lies in (0, this).
double maxFailureAngle(const WedgeAngles& angles);

// Delta = cos(alpha + delta) + sin(alpha + delta) cot(beta + phi), beta in radians.
double wedgeDelta(const WedgeAngles& angles, double failureAngle);

// Dimensionless N factors of the 2-D wedge at failure-plane angle beta (radians).
EarthmovingTerms wideBladeFactors(const WedgeAngles& angles, double failureAngle);

// Plan radius of a side crescent, r = D (cot alpha + cot beta), m.
double crescentRadius(double rakeAngle, double failureAngle, double workingDepth);

// Half-angle rho' of the side crescents (radians): cos rho' = cot alpha / (cot alpha + cot beta); 0 for beta >= 90 deg.
double crescentHalfAngle(double rakeAngle, double failureAngle);

// Dimensionless N factors of the McKyes-Ali narrow blade (central wedge of width w plus side crescents).
EarthmovingTerms narrowBladeFactors(const WedgeAngles& angles, double failureAngle, double workingDepth,
                                    double toolWidth);

EarthmovingTerms bladeFactors(ToolModel model, const WedgeAngles& angles, double failureAngle,
                              double workingDepth, double toolWidth);

// P = w (gamma g D^2 N_gamma + c D N_c + gamma v^2 D N_a + c_a D N_ca + q D N_q), N.
double cuttingForce(const CuttingProblem& problem, const EarthmovingTerms& factors);

struct CuttingSolution {
  EarthmovingTerms factors;          // N factors, dimensionless
  EarthmovingTerms failureAngleDeg;  // beta each factor was evaluated at, degrees (all equal for MinimumCuttingForce)
  double cuttingForce;               // P, resultant of blade normal force and soil-tool friction, N
  double draughtForce;               // F = P sin(alpha + delta) + c_a D w cot(alpha), horizontal, N
  double verticalForce;              // V = P cos(alpha + delta) - c_a D w, pulling the blade down, N
};

// Validates the problem, chooses beta by the rule and evaluates the UEE.
CuttingSolution solveCutting(const CuttingProblem& problem, ToolModel model = ToolModel::Narrow,
                             FailureAngleRule rule = FailureAngleRule::MinimumCuttingForce);

}  // namespace soiluee
