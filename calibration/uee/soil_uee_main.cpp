// SPDX-License-Identifier: GPL-2.0-or-later
//
// soil-uee: failure-plane angle, N factors and blade forces of a soil-cutting blade from the Universal
// Earthmoving Equation (McKyes 1985; narrow blades after McKyes & Ali 1977).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <stdexcept>
#include <string>

#include "universal_earthmoving.h"

namespace {

using soiluee::CuttingInput;
using soiluee::CuttingProblem;
using soiluee::FailureAngleRule;
using soiluee::ToolModel;

constexpr int kUsageErrorExit = 2;
constexpr double kPi = 3.14159265358979323846;

struct NumericOption {
  const char* flag;
  double CuttingProblem::*field;
  CuttingInput input;
  const char* quantity;
  const char* unit;
  const char* range;
  bool required;  // optional ones default to 0
};

const NumericOption kNumericOptions[] = {
    {"--width", &CuttingProblem::toolWidth, CuttingInput::ToolWidth, "tool width w", "m", "> 0", true},
    {"--rake", &CuttingProblem::rakeAngleDeg, CuttingInput::RakeAngle,
     "rake angle alpha (blade face from the horizontal)", "deg", "0 < alpha <= 90", true},
    {"--depth", &CuttingProblem::workingDepth, CuttingInput::WorkingDepth, "working depth D", "m", "> 0", true},
    {"--density", &CuttingProblem::bulkDensity, CuttingInput::BulkDensity, "soil bulk density gamma", "kg/m^3",
     "> 0", true},
    {"--cohesion", &CuttingProblem::soilCohesion, CuttingInput::SoilCohesion, "soil cohesion c", "Pa", ">= 0", true},
    {"--phi", &CuttingProblem::internalFrictionDeg, CuttingInput::InternalFriction,
     "soil internal friction angle phi", "deg", "0 < phi < 90", true},
    {"--delta", &CuttingProblem::soilToolFrictionDeg, CuttingInput::SoilToolFriction,
     "soil-tool friction angle delta", "deg", "0 <= delta < 90", true},
    {"--speed", &CuttingProblem::toolSpeed, CuttingInput::ToolSpeed, "tool speed v", "m/s", ">= 0", true},
    {"--adhesion", &CuttingProblem::soilToolAdhesion, CuttingInput::SoilToolAdhesion, "soil-tool adhesion c_a",
     "Pa", ">= 0", false},
    {"--surcharge", &CuttingProblem::surcharge, CuttingInput::Surcharge, "surcharge q on the soil surface", "Pa",
     ">= 0", false},
};

struct Options {
  CuttingProblem problem{};
  ToolModel model = ToolModel::Narrow;
  FailureAngleRule rule = FailureAngleRule::MinimumCuttingForce;
  bool csv = false;
  bool help = false;
  std::string liggghtsInclude;  // empty: none written
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void printHelp() {
  std::printf(
      "Usage: soil-uee --width W --rake ALPHA --depth D --density GAMMA --cohesion C --phi PHI --delta DELTA\n"
      "                --speed V [--adhesion CA] [--surcharge Q] [--model narrow|wide]\n"
      "                [--beta-mode total|chart] [--csv] [--liggghts-include FILE]\n\n"
      "Soil cutting force of a blade from the Universal Earthmoving Equation (McKyes 1985):\n"
      "  P = w (gamma g D^2 N_gamma + c D N_c + gamma v^2 D N_a + c_a D N_ca + q D N_q),  g = %.2f m/s^2\n"
      "  draught F = P sin(alpha + delta) + c_a D w cot(alpha)  (horizontal, against travel)\n"
      "  vertical V = P cos(alpha + delta) - c_a D w            (positive pulls the blade into the soil)\n\n"
      "Soil and tool (SI units; values may also be given as --option=value):\n",
      soiluee::kGravity);
  for (const NumericOption& option : kNumericOptions)
    std::printf("  %-12s %s [%s], %s; %s\n", option.flag, option.quantity, option.unit, option.range,
                option.required ? "required" : "default 0");
  std::printf(
      "\nModel:\n"
      "  --model narrow     central wedge of width w plus two side crescents (McKyes & Ali 1977); default\n"
      "  --model wide       2-D wedge, no side effects (wide blade)\n"
      "  --beta-mode total  one failure-plane angle beta*, the one minimising P; default\n"
      "  --beta-mode chart  each N factor at its own minimising beta, as read off design charts\n"
      "                     (N_ca at N_c's beta); without adhesion a lower bound on P\n\n"
      "Output:\n"
      "  --csv              a header line and one data line instead of the report\n"
      "  --liggghts-include FILE\n"
      "                     also write FILE, a LIGGGHTS include defining ueeFailureAngle (beta*, deg) and\n"
      "                     ueeFailureZoneReach = D (cot alpha + cot beta*) (m): the wedge's length at the\n"
      "                     surface and the crescents' radius (needs --beta-mode total)\n"
      "  --help             this text\n\n"
      "Invalid input is reported on stderr with the option and its valid range; exit code %d.\n",
      kUsageErrorExit);
}

double parseNumber(const char* flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    throw UsageError(std::string(flag) + ": expected a finite number, got '" + text + "'");
  return value;
}

Options parseArguments(int argc, char** argv) {
  Options options;
  bool given[std::size(kNumericOptions)] = {};
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i];
    std::string value;
    bool hasInlineValue = false;
    if (const auto equals = flag.find('='); equals != std::string::npos) {
      value = flag.substr(equals + 1);
      flag.resize(equals);
      hasInlineValue = true;
    }
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      return options;
    }
    if (flag == "--csv") {
      if (hasInlineValue) throw UsageError("--csv takes no value");
      options.csv = true;
      continue;
    }
    if (!hasInlineValue) {
      if (i + 1 >= argc) throw UsageError(flag + ": missing value");
      value = argv[++i];
    }
    if (flag == "--model") {
      if (value != "narrow" && value != "wide")
        throw UsageError("--model: expected 'narrow' or 'wide', got '" + value + "'");
      options.model = value == "narrow" ? ToolModel::Narrow : ToolModel::Wide;
      continue;
    }
    if (flag == "--liggghts-include") {
      if (value.empty()) throw UsageError("--liggghts-include: expected a file name");
      options.liggghtsInclude = value;
      continue;
    }
    if (flag == "--beta-mode") {
      if (value != "total" && value != "chart")
        throw UsageError("--beta-mode: expected 'total' or 'chart', got '" + value + "'");
      options.rule = value == "total" ? FailureAngleRule::MinimumCuttingForce : FailureAngleRule::ChartMinima;
      continue;
    }
    std::size_t index = 0;
    while (index < std::size(kNumericOptions) && flag != kNumericOptions[index].flag) ++index;
    if (index == std::size(kNumericOptions)) throw UsageError("unknown option '" + flag + "'; see soil-uee --help");
    if (given[index]) throw UsageError(flag + " given twice");
    given[index] = true;
    options.problem.*kNumericOptions[index].field = parseNumber(kNumericOptions[index].flag, value);
  }
  for (std::size_t index = 0; index < std::size(kNumericOptions); ++index)
    if (kNumericOptions[index].required && !given[index])
      throw UsageError(std::string("missing ") + kNumericOptions[index].flag + " (" +
                       kNumericOptions[index].quantity + " [" + kNumericOptions[index].unit + "])");
  if (!options.liggghtsInclude.empty() && options.rule != FailureAngleRule::MinimumCuttingForce)
    throw UsageError("--liggghts-include needs --beta-mode total: the failure zone has one failure plane");
  return options;
}

std::string flagsFor(CuttingInput input) {
  if (input == CuttingInput::AngleSum) return "--rake + --delta + --phi";
  for (const NumericOption& option : kNumericOptions)
    if (option.input == input) return option.flag;
  return "input";
}

void printCsv(const Options& options, const soiluee::CuttingSolution& s) {
  const CuttingProblem& p = options.problem;
  const auto& b = s.failureAngleDeg;
  const auto& n = s.factors;
  std::printf(
      "model,beta_mode,width_m,rake_deg,depth_m,density_kg_m3,cohesion_Pa,phi_deg,delta_deg,speed_m_s,"
      "adhesion_Pa,surcharge_Pa,beta_N_gamma_deg,beta_N_c_deg,beta_N_a_deg,beta_N_ca_deg,beta_N_q_deg,"
      "N_gamma,N_c,N_a,N_ca,N_q,P_N,F_N,V_N\n");
  std::printf("%s,%s", options.model == ToolModel::Narrow ? "narrow" : "wide",
              options.rule == FailureAngleRule::MinimumCuttingForce ? "total" : "chart");
  for (double value : {p.toolWidth, p.rakeAngleDeg, p.workingDepth, p.bulkDensity, p.soilCohesion,
                       p.internalFrictionDeg, p.soilToolFrictionDeg, p.toolSpeed, p.soilToolAdhesion, p.surcharge,
                       b.weight, b.cohesion, b.inertia, b.adhesion, b.surcharge, n.weight, n.cohesion, n.inertia,
                       n.adhesion, n.surcharge, s.cuttingForce, s.draughtForce, s.verticalForce})
    std::printf(",%.10g", value);
  std::printf("\n");
}

void printReport(const Options& options, const soiluee::CuttingSolution& s) {
  const CuttingProblem& p = options.problem;
  const bool narrow = options.model == ToolModel::Narrow;
  const bool total = options.rule == FailureAngleRule::MinimumCuttingForce;
  std::printf("soil-uee: Universal Earthmoving Equation, %s, %s\n",
              narrow ? "narrow blade with side crescents (McKyes & Ali 1977)" : "wide blade, 2-D wedge",
              total ? "beta minimising P" : "chart-style beta per N factor");
  std::printf("inputs\n");
  for (const NumericOption& option : kNumericOptions)
    std::printf("  %-50s %10g %s\n", option.quantity, p.*option.field, option.unit);
  if (total) {
    std::printf("failure plane\n  beta*        %.3f deg from the horizontal\n", s.failureAngleDeg.weight);
    if (narrow) {
      const double beta = s.failureAngleDeg.weight * kPi / 180.0;
      const double rake = p.rakeAngleDeg * kPi / 180.0;
      std::printf("  crescents    radius r = %.4g m, half-angle rho' = %.3f deg\n",
                  soiluee::crescentRadius(rake, beta, p.workingDepth),
                  soiluee::crescentHalfAngle(rake, beta) * 180.0 / kPi);
    }
  }
  std::printf("N factors (dimensionless)   at beta [deg]\n");
  const auto printFactor = [](const char* name, double factor, double betaDeg) {
    std::printf("  %-8s %12.6f   %8.3f\n", name, factor, betaDeg);
  };
  printFactor("N_gamma", s.factors.weight, s.failureAngleDeg.weight);
  printFactor("N_c", s.factors.cohesion, s.failureAngleDeg.cohesion);
  printFactor("N_a", s.factors.inertia, s.failureAngleDeg.inertia);
  printFactor("N_ca", s.factors.adhesion, s.failureAngleDeg.adhesion);
  printFactor("N_q", s.factors.surcharge, s.failureAngleDeg.surcharge);
  std::printf("forces\n");
  std::printf("  cutting force P   %12.4f N\n", s.cuttingForce);
  std::printf("  draught F         %12.4f N  (horizontal)\n", s.draughtForce);
  std::printf("  vertical V        %12.4f N  (positive pulls the blade into the soil)\n", s.verticalForce);
}

// The reach of the failed soil for a deck, e.g. the active zone around the tool (examples/common/active_zone.in).
void writeLiggghtsInclude(const Options& options, const soiluee::CuttingSolution& s) {
  const CuttingProblem& p = options.problem;
  const double beta = s.failureAngleDeg.weight;
  const double reach = soiluee::crescentRadius(p.rakeAngleDeg * kPi / 180.0, beta * kPi / 180.0, p.workingDepth);
  FILE* out = std::fopen(options.liggghtsInclude.c_str(), "w");
  if (!out) throw UsageError("--liggghts-include: cannot write '" + options.liggghtsInclude + "'");
  std::fprintf(out,
               "# Written by soil-uee (%s blade): failure plane and reach of the failed soil at the surface\n"
               "variable ueeFailureAngle equal %.10g      # beta*, from the horizontal (deg)\n"
               "variable ueeFailureZoneReach equal %.10g  # D (cot alpha + cot beta*) (m)\n",
               options.model == ToolModel::Narrow ? "narrow" : "wide", beta, reach);
  if (std::fclose(out) != 0) throw UsageError("--liggghts-include: cannot write '" + options.liggghtsInclude + "'");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parseArguments(argc, argv);
    if (options.help) {
      printHelp();
      return 0;
    }
    const soiluee::CuttingSolution solution = soiluee::solveCutting(options.problem, options.model, options.rule);
    options.csv ? printCsv(options, solution) : printReport(options, solution);
    if (!options.liggghtsInclude.empty()) writeLiggghtsInclude(options, solution);
    return 0;
  } catch (const UsageError& error) {
    std::fprintf(stderr, "soil-uee: %s\n", error.what());
  } catch (const soiluee::InvalidCuttingInput& error) {
    std::fprintf(stderr, "soil-uee: %s: %s\n", flagsFor(error.input()).c_str(), error.what());
  }
  return kUsageErrorExit;
}
