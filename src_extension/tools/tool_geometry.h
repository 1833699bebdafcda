// SPDX-License-Identifier: GPL-2.0-or-later
//
// A library of tillage tools as closed triangle meshes, for `soil-tool` and LIGGGHTS moving-mesh
// walls: the flat blade of soil-blade, a chisel tine, a sweep (duck-foot share) and a subsoiler.
//
// Axes as for the blade: +x is travel, y lateral, +z up. Each tool is placed with its lowest point
// at workingDepth below the soil surface, its foremost point at x = frontX and its mid-width at
// y = centreY; its top is surfaceClearance above the surface. Each closed shell is wound
// counter-clockwise seen from outside, with unit outward normals.
#pragma once

#include <string>
#include <vector>

#include "blade_geometry.h"

namespace soil_tool {

using soil_blade::Facet;
using soil_blade::Vec3;

// Placement common to every shape (m).
struct Placement {
  double workingDepth = 0.15;      // lowest point below the surface
  double surfaceClearance = 0.1;   // top of the tool above the surface
  double surfaceHeight = 0.0;      // z of the undisturbed soil surface
  double frontX = 0.0;             // x of the foremost point
  double centreY = 0.0;            // y of the mid-width
};

// Shape parameters; lengths in m, angles in degrees. Defaults: common soil-bin sizes.
struct FlatBladeSpec {  // soil-blade's plate; frontX is its cutting edge
  double width = 0.1;
  double rakeAngleDeg = 45.0;
  double thickness = 0.01;
};

struct ChiselTineSpec {  // a shank leaning back, a wedge point ahead of its foot
  double width = 0.05;            // lateral, shank and point alike
  double rakeAngleDeg = 25.0;     // point's upper face to the horizontal, (0, 90)
  double pointLength = 0.1;       // nose to the shank's back face, along travel
  double shankLeanDeg = 10.0;     // shank from the vertical, top behind its foot, [0, 60]
  double shankThickness = 0.025;  // normal to the shank's faces
};

struct SweepSpec {  // a V-shaped share of two lifted wings on a vertical shank
  double width = 0.3;           // span of the wing tips
  double wingAngleDeg = 35.0;   // each cutting edge to the direction of travel, [15, 75]
  double liftAngleDeg = 20.0;   // wing surface to the horizontal, rising behind the cutting edge, [0, 45]
  double wingChord = 0.08;      // cutting edge to trailing edge, along travel
  double thickness = 0.008;     // share plate, vertical
  double shankWidth = 0.03;     // lateral
  double shankThickness = 0.025;  // along travel
};

struct SubsoilerSpec {  // a vertical shank bending forward through an arc into a wedge foot
  double width = 0.025;           // lateral
  double shankThickness = 0.03;   // normal to the shank's faces
  double bendRadius = 0.15;       // of the shank's centre line
  double footAngleDeg = 25.0;     // foot below the horizontal, pointing ahead and down, [5, 80]
  double footLength = 0.12;       // straight foot after the bend, along its centre line
};

enum class Shape { FlatBlade, ChiselTine, Sweep, Subsoiler };

// A tool: its shape, its parameters, its placement.
struct ToolSpec {
  Shape shape = Shape::ChiselTine;
  FlatBladeSpec blade;
  ChiselTineSpec chisel;
  SweepSpec sweep;
  SubsoilerSpec subsoiler;
  Placement placement;
};

// One command-line option of a shape: flag, meaning with unit and range, the value it sets.
struct Parameter {
  const char* flag;
  const char* help;
  double* value;
};

// "blade", "chisel", "sweep", "subsoiler"; throws std::invalid_argument for another name.
Shape shapeFromName(const std::string& name);
const char* shapeName(Shape shape);
// The shape's own options, then the placement's.
std::vector<Parameter> parameters(ToolSpec& spec);

// Closed shells of the tool, each a list of facets; throws std::invalid_argument naming the option
// and its valid range for bad parameters.
std::vector<std::vector<Facet>> toolShells(const ToolSpec& spec);
// All shells' facets in one list, as written to the STL.
std::vector<Facet> toolFacets(const ToolSpec& spec);

// A prism: the simple polygon `profile` (x, z; counter-clockwise with x to the right and z up) swept
// from y0 to y1 > y0. Its caps are triangulated by ear clipping.
std::vector<Facet> extrudeProfile(const std::vector<std::array<double, 2>>& profile, double y0, double y1);

}  // namespace soil_tool
