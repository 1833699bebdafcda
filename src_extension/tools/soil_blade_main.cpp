// SPDX-License-Identifier: GPL-2.0-or-later
//
// soil-blade: writes the ASCII STL of a flat tillage blade for a LIGGGHTS moving-mesh wall.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blade_geometry.h"
#include "command_line.h"

namespace {

constexpr int kBadUsage = 2;
constexpr int kWriteFailed = 1;

struct NumericOption {
  const char* flag;
  const char* help;
  double* target;
};

constexpr std::size_t kNumericOptionCount = 8;

std::array<NumericOption, kNumericOptionCount> numericOptions(soil_blade::BladeSpec& spec) {
  return {{
      {"--width", "blade width w, lateral (y), m; > 0 (paper: 0.1)", &spec.bladeWidth},
      {"--rake", "rake angle alpha between cutting face and horizontal, deg; in (0, 90] (paper: 45)",
       &spec.rakeAngleDeg},
      {"--depth", "working depth D of the tip below the soil surface, m; > 0 (paper: 0.15)", &spec.workingDepth},
      {"--thickness", "plate thickness t, normal to the face, m; > 0 and t*cos(rake) < depth",
       &spec.bladeThickness},
      {"--clearance", "height of the face's top edge above the soil surface, m; >= 0", &spec.surfaceClearance},
      {"--surface-z", "height z of the undisturbed soil surface, m", &spec.surfaceHeight},
      {"--tip-x", "x of the tip (lowest edge) at the start, m", &spec.tipX},
      {"--centre-y", "y of the blade's mid-width, m", &spec.centreY},
  }};
}

void printHelp() {
  std::cout << "Usage: soil-blade [options] --output FILE.stl\n\n"
               "Writes an ASCII STL of a flat tillage blade (a closed thin box, 12 triangles with outward\n"
               "normals) for `fix mesh/surface file FILE.stl type 1` in LIGGGHTS, and prints a summary.\n"
               "Axes: +x is the direction of travel, y is lateral, +z is up. The cutting face looks ahead (+x)\n"
               "and leans back at the rake angle; the thickness lies behind the face. The tip is the\n"
               "blade's lowest edge (bottom end meets back), placed at x = tip-x, mid-width at y = centre-y,\n"
               "z = surface-z - depth; the face's bottom (cutting) edge is thickness*sin(rake) ahead of and\n"
               "thickness*cos(rake) above the tip, and the face's top edge is at surface-z + clearance.\n\n"
               "Options (SI units; default in brackets; --name=VALUE also works):\n";
  soil_blade::BladeSpec defaults;
  for (const NumericOption& option : numericOptions(defaults))
    std::cout << "  " << option.flag << " VALUE\n      " << option.help << " [" << *option.target << "]\n";
  std::cout << "  --output FILE\n      path of the ASCII STL to write (required)\n"
               "  --help\n      print this help and exit\n\n"
               "Bad input is reported on stderr with the option and its valid range; exit code 2.\n";
}

[[noreturn]] void failUsage(const std::string& message) {
  std::cerr << "soil-blade: " << message << " (see soil-blade --help)\n";
  std::exit(kBadUsage);
}

double parseNumber(const std::string& flag, const std::string& text) {
  std::size_t consumed = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &consumed);
  } catch (const std::exception&) {
    consumed = 0;
  }
  if (consumed == 0 || consumed != text.size() || !std::isfinite(value))
    failUsage(flag + " needs a finite number, got '" + text + "'");
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  soil_blade::BladeSpec spec;
  const auto options = numericOptions(spec);

  std::string outputPath;
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i], value;
    const bool inlineValue = soil_cli::splitInlineValue(flag, value);
    if (soil_cli::isHelp(flag)) {
      printHelp();
      return 0;
    }
    const auto numeric = std::find_if(options.begin(), options.end(),
                                      [&flag](const NumericOption& option) { return flag == option.flag; });
    if (numeric == options.end() && flag != "--output") failUsage("unknown option '" + flag + "'");
    if (!inlineValue) {
      if (i + 1 >= argc) failUsage(flag + " needs a value");
      value = argv[++i];
    }
    if (numeric == options.end())
      outputPath = value;
    else
      *numeric->target = parseNumber(flag, value);
  }
  if (outputPath.empty()) failUsage("--output FILE.stl is required");

  soil_blade::BladeLayout layout;
  std::vector<soil_blade::Facet> facets;
  try {
    layout = soil_blade::layOutBlade(spec);
    facets = soil_blade::bladeFacets(spec);
  } catch (const std::invalid_argument& error) {
    failUsage(error.what());
  }

  std::ofstream stl(outputPath);
  soil_blade::writeAsciiStl(stl, facets, "soil_blade");
  stl.close();
  if (!stl) {
    std::cerr << "soil-blade: could not write " << outputPath << "\n";
    return kWriteFailed;
  }

  std::cout << "soil-blade: wrote " << outputPath << " (" << facets.size() << " facets, closed box)\n"
            << "  width " << spec.bladeWidth << " m, rake " << spec.rakeAngleDeg << " deg, thickness "
            << spec.bladeThickness << " m, face length " << layout.faceLength << " m\n"
            << "  tip (lowest edge, mid-width) at x " << layout.tip.x << " m, y " << layout.tip.y << " m, z "
            << layout.tip.z << " m = " << spec.workingDepth << " m below the surface z " << spec.surfaceHeight
            << " m\n"
            << "  cutting edge (face bottom, foremost) at x " << layout.cuttingEdge.x << " m, z "
            << layout.cuttingEdge.z << " m\n"
            << "  face top " << spec.surfaceClearance << " m above the surface; face area wetted below the surface "
            << layout.wettedFaceArea << " m^2\n";
  return 0;
}
