// SPDX-License-Identifier: GPL-2.0-or-later
//
// Geometry of a flat tillage blade as a closed thin box, for a LIGGGHTS moving-mesh wall.
//
// Axes: +x is the direction of travel, y is lateral, +z is up. The cutting face looks ahead (+x)
// and leans back at the rake angle: its plane is inclined at rakeAngle to the horizontal and its
// top edge lies behind (smaller x than) its bottom edge. The thickness is behind the face. The tip,
// the blade's lowest edge (where the bottom end meets the back), sits at workingDepth below the
// soil surface, so no part of the blade cuts deeper than the working depth.
#pragma once

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

namespace soil_blade {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// One STL triangle: vertices counter-clockwise seen from outside, normal of unit length pointing out.
struct Facet {
  Vec3 normal;
  std::array<Vec3, 3> vertices;
};

// What the user asks for; lengths and heights in m, angles in degrees.
struct BladeSpec {
  double bladeWidth = 0.1;         // m, lateral extent along y
  double rakeAngleDeg = 45.0;      // deg, cutting face to horizontal, in (0, 90]
  double workingDepth = 0.15;      // m, tip below the soil surface
  double bladeThickness = 0.01;    // m, plate thickness normal to the face
  double surfaceClearance = 0.05;  // m, top of the cutting face above the soil surface
  double surfaceHeight = 0.0;      // m, z of the undisturbed soil surface
  double tipX = 0.0;               // m, x of the tip
  double centreY = 0.0;            // m, y of the blade's mid-width
};

// Derived placement, for summaries and checks.
struct BladeLayout {
  Vec3 tip;                     // m, mid-width point of the lowest edge
  Vec3 cuttingEdge;             // m, mid-width point of the face's bottom edge (the foremost edge)
  Vec3 faceNormal;              // outward unit normal of the cutting face
  double faceLength = 0.0;      // m, cutting face from bottom edge to top edge, along the slope
  double wettedFaceArea = 0.0;  // m^2, part of the cutting face below the soil surface
};

// Throws std::invalid_argument naming the command-line option and its valid range.
void validate(const BladeSpec& spec);

// Throws std::invalid_argument "<option> must be <validRange> (got <value>)" unless ok.
void requireOption(bool ok, const char* option, const std::string& validRange, double value);

// Unit normal of the triangle a, b, c by its counter-clockwise winding.
Vec3 windingNormal(const Vec3& a, const Vec3& b, const Vec3& c);

// Validates, then places the blade.
BladeLayout layOutBlade(const BladeSpec& spec);

// The closed box as 12 outward-facing triangles; validates.
std::vector<Facet> bladeFacets(const BladeSpec& spec);

// ASCII STL as LIGGGHTS' `fix mesh/surface file` reads it; coordinates in m.
void writeAsciiStl(std::ostream& out, const std::vector<Facet>& facets, const std::string& solidName);

}  // namespace soil_blade
