// SPDX-License-Identifier: GPL-2.0-or-later
//
// soil-tool: writes the ASCII STL of a tillage tool of the library (tool_geometry.h) for a LIGGGHTS
// moving-mesh wall: soil-tool SHAPE [--option VALUE ...] --output FILE.stl.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "command_line.h"
#include "tool_geometry.h"

namespace {

constexpr int kBadUsage = 2;
constexpr int kWriteFailed = 1;
const char* const kShapes[] = {"blade", "chisel", "sweep", "subsoiler"};

void printHelp(const char* shapeName) {
  std::cout << "Usage: soil-tool SHAPE [options] --output FILE.stl\n\n"
               "Writes an ASCII STL of a tillage tool (closed shells of outward triangles) for\n"
               "`fix mesh/surface file FILE.stl type 1` in LIGGGHTS. Axes: +x travel, y lateral, +z up. The\n"
               "tool's lowest point is --depth below --surface-z, its foremost point at --front-x, its\n"
               "mid-width at --centre-y, its top --clearance above the surface. SHAPE: blade, chisel, sweep,\n"
               "subsoiler. SI units; defaults in brackets; --name=VALUE also works.\n";
  for (const char* name : kShapes) {
    if (shapeName && std::string(shapeName) != name) continue;
    soil_tool::ToolSpec spec;
    spec.shape = soil_tool::shapeFromName(name);
    std::cout << "\n" << name << ":\n";
    for (const soil_tool::Parameter& p : soil_tool::parameters(spec))
      std::cout << "  " << p.flag << " VALUE\n      " << p.help << " [" << *p.value << "]\n";
  }
  std::cout << "\n  --output FILE   the ASCII STL to write (required)\n  --help          this help\n\n"
               "Bad input is reported on stderr with the option and its valid range; exit code 2.\n";
}

[[noreturn]] void failUsage(const std::string& message) {
  std::cerr << "soil-tool: " << message << " (see soil-tool --help)\n";
  std::exit(kBadUsage);
}

double number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    failUsage(flag + " needs a finite number, got '" + text + "'");
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || soil_cli::isHelp(argv[1])) {
    printHelp(nullptr);
    return argc < 2 ? kBadUsage : 0;
  }
  soil_tool::ToolSpec spec;
  try {
    spec.shape = soil_tool::shapeFromName(argv[1]);
  } catch (const std::invalid_argument& error) {
    failUsage(error.what());
  }
  std::map<std::string, double*> options;
  for (const soil_tool::Parameter& p : soil_tool::parameters(spec)) options[p.flag] = p.value;

  std::string output;
  for (int i = 2; i < argc; ++i) {
    std::string flag = argv[i], value;
    const bool inlineValue = soil_cli::splitInlineValue(flag, value);
    if (soil_cli::isHelp(flag)) {
      printHelp(argv[1]);
      return 0;
    }
    if (flag != "--output" && !options.count(flag))
      failUsage("unknown option '" + flag + "' for shape " + argv[1]);
    if (!inlineValue) {
      if (i + 1 >= argc) failUsage(flag + " needs a value");
      value = argv[++i];
    }
    if (flag == "--output")
      output = value;
    else
      *options[flag] = number(flag, value);
  }
  if (output.empty()) failUsage("--output FILE.stl is required");

  std::vector<std::vector<soil_tool::Facet>> shells;
  try {
    shells = soil_tool::toolShells(spec);
  } catch (const std::invalid_argument& error) {
    failUsage(error.what());
  }
  std::vector<soil_tool::Facet> facets;
  for (const auto& shell : shells) facets.insert(facets.end(), shell.begin(), shell.end());

  std::ofstream stl(output);
  soil_blade::writeAsciiStl(stl, facets, std::string("soil_tool_") + argv[1]);
  stl.close();
  if (!stl) {
    std::cerr << "soil-tool: could not write " << output << "\n";
    return kWriteFailed;
  }

  double lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<double>::max();
    hi[d] = -lo[d];
  }
  for (const soil_tool::Facet& facet : facets)
    for (const soil_tool::Vec3& v : facet.vertices) {
      const double c[3] = {v.x, v.y, v.z};
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], c[d]);
        hi[d] = std::max(hi[d], c[d]);
      }
    }
  std::cout << "soil-tool: wrote " << output << " (" << argv[1] << ", " << facets.size() << " facets in "
            << shells.size() << " closed shell" << (shells.size() > 1 ? "s" : "") << ")\n"
            << "  x " << lo[0] << " to " << hi[0] << " m (foremost point), y " << lo[1] << " to " << hi[1]
            << " m, z " << lo[2] << " (lowest point, " << spec.placement.workingDepth << " m below the surface z "
            << spec.placement.surfaceHeight << " m) to " << hi[2] << " m\n";
  return 0;
}
