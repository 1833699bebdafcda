// SPDX-License-Identifier: GPL-2.0-or-later
//
// Unit tests of the tillage-blade geometry behind `soil-blade`: closed outward box, area, rake,
// placement of tip and face, STL round trip, rejection of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "blade_geometry.h"

namespace soil_blade {
// Readable test names in CTest instead of the spec's raw bytes.
void PrintTo(const BladeSpec& spec, std::ostream* out) { *out << "rake " << spec.rakeAngleDeg << " deg"; }
}  // namespace soil_blade

namespace {

using soil_blade::BladeSpec;
using soil_blade::Facet;
using soil_blade::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kLengthTolerance = 1e-12;  // m; the geometry is a few trig evaluations of metre-scale input

Vec3 minus(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

Vec3 windingCross(const Facet& facet) {
  return cross(minus(facet.vertices[1], facet.vertices[0]), minus(facet.vertices[2], facet.vertices[0]));
}

double triangleArea(const Facet& facet) { return 0.5 * norm(windingCross(facet)); }

std::vector<Vec3> allVertices(const std::vector<Facet>& facets) {
  std::vector<Vec3> vertices;
  for (const Facet& facet : facets) vertices.insert(vertices.end(), facet.vertices.begin(), facet.vertices.end());
  return vertices;
}

// Mean of the box's distinct corners (each corner appears in several triangles, so dedupe first).
Vec3 solidCentroid(const std::vector<Facet>& facets) {
  std::vector<Vec3> corners;
  for (const Vec3& v : allVertices(facets)) {
    const bool seen = std::any_of(corners.begin(), corners.end(),
                                  [&v](const Vec3& c) { return norm(minus(c, v)) < kLengthTolerance; });
    if (!seen) corners.push_back(v);
  }
  EXPECT_EQ(corners.size(), 8u) << "a box has eight corners";
  Vec3 sum;
  for (const Vec3& c : corners) sum = {sum.x + c.x, sum.y + c.y, sum.z + c.z};
  const double n = static_cast<double>(corners.size());
  return {sum.x / n, sum.y / n, sum.z / n};
}

// The cutting face is the only side whose outward normal points both ahead (+x) and not downwards;
// the bottom end also looks ahead but downwards, the back and top look behind, the ends sideways.
std::vector<Facet> cuttingFace(const std::vector<Facet>& facets) {
  std::vector<Facet> face;
  std::copy_if(facets.begin(), facets.end(), std::back_inserter(face),
               [](const Facet& f) { return f.normal.x > 1e-9 && f.normal.z > -1e-9; });
  return face;
}

double faceLengthFromInput(const BladeSpec& spec) {
  // Tip (back edge) at depth D; the face's bottom edge is t*cos(rake) higher; its top is clearance
  // above the surface. Slope length = vertical rise / sin(rake).
  const double rake = spec.rakeAngleDeg * kPi / 180.0;
  return (spec.workingDepth - spec.bladeThickness * std::cos(rake) + spec.surfaceClearance) / std::sin(rake);
}

class BladeGeometry : public ::testing::TestWithParam<BladeSpec> {
 protected:
  const BladeSpec spec = GetParam();
  const std::vector<Facet> facets = soil_blade::bladeFacets(spec);
};

TEST_P(BladeGeometry, IsClosedBoxOfTwelveConsistentlyWoundTriangles) {
  ASSERT_EQ(facets.size(), 12u);
  // Closed with consistent winding: every directed edge is matched by exactly one reversed edge.
  const auto key = [](const Vec3& a, const Vec3& b) {
    const auto round = [](double v) { return std::llround(v * 1e9); };  // nm grid merges equal corners
    return std::make_tuple(round(a.x), round(a.y), round(a.z), round(b.x), round(b.y), round(b.z));
  };
  std::map<decltype(key(Vec3{}, Vec3{})), int> directedEdges;
  for (const Facet& facet : facets)
    for (int i = 0; i < 3; ++i) ++directedEdges[key(facet.vertices[i], facet.vertices[(i + 1) % 3])];
  for (const Facet& facet : facets) {
    for (int i = 0; i < 3; ++i) {
      const Vec3& a = facet.vertices[i];
      const Vec3& b = facet.vertices[(i + 1) % 3];
      EXPECT_EQ(directedEdges[key(a, b)], 1) << "edge used twice in the same direction";
      EXPECT_EQ(directedEdges[key(b, a)], 1) << "edge without a reversed partner: solid not closed";
    }
  }
}

TEST_P(BladeGeometry, SurfaceAreaAndVolumeAreThoseOfTheThinBox) {
  const double w = spec.bladeWidth;
  const double t = spec.bladeThickness;
  const double L = faceLengthFromInput(spec);
  double area = 0.0;
  double signedVolume = 0.0;  // divergence theorem: positive only if the normals point out
  for (const Facet& facet : facets) {
    area += triangleArea(facet);
    signedVolume += dot(facet.vertices[0], cross(facet.vertices[1], facet.vertices[2])) / 6.0;
  }
  EXPECT_NEAR(area, 2.0 * (w * L + w * t + L * t), 1e-12);
  EXPECT_NEAR(signedVolume, w * L * t, 1e-12);
  EXPECT_NEAR(soil_blade::layOutBlade(spec).faceLength, L, kLengthTolerance);
}

TEST_P(BladeGeometry, NormalsAreUnitOutwardAndMatchTheWinding) {
  const Vec3 centroid = solidCentroid(facets);
  const std::vector<Vec3> corners = allVertices(facets);
  for (const Facet& facet : facets) {
    EXPECT_NEAR(norm(facet.normal), 1.0, 1e-12);
    const Vec3 winding = windingCross(facet);
    EXPECT_NEAR(dot(winding, facet.normal) / norm(winding), 1.0, 1e-12) << "normal disagrees with CCW winding";
    const Vec3 faceCentre{(facet.vertices[0].x + facet.vertices[1].x + facet.vertices[2].x) / 3.0,
                          (facet.vertices[0].y + facet.vertices[1].y + facet.vertices[2].y) / 3.0,
                          (facet.vertices[0].z + facet.vertices[1].z + facet.vertices[2].z) / 3.0};
    EXPECT_GT(dot(minus(faceCentre, centroid), facet.normal), 0.0) << "normal points into the blade";
    // Convex solid: no corner lies in front of any facet's plane.
    for (const Vec3& corner : corners)
      EXPECT_LE(dot(minus(corner, facet.vertices[0]), facet.normal), kLengthTolerance);
  }
}

TEST_P(BladeGeometry, CuttingFaceIsInclinedAtTheRakeAngleAndLeansBack) {
  const std::vector<Facet> face = cuttingFace(facets);
  ASSERT_EQ(face.size(), 2u) << "the cutting face is one rectangle";
  const double rake = spec.rakeAngleDeg * kPi / 180.0;
  for (const Facet& facet : face) {
    EXPECT_NEAR(facet.normal.x, std::sin(rake), 1e-12);
    EXPECT_NEAR(facet.normal.y, 0.0, 1e-12);
    EXPECT_NEAR(facet.normal.z, std::cos(rake), 1e-12);
  }
  // The slope of the face itself, from its lowest to its highest corner, read off the vertices.
  const std::vector<Vec3> corners = allVertices(face);
  const auto [low, high] = std::minmax_element(corners.begin(), corners.end(),
                                               [](const Vec3& a, const Vec3& b) { return a.z < b.z; });
  const double rise = high->z - low->z;
  const double setBack = low->x - high->x;  // > 0 when the top is behind the bottom edge
  EXPECT_NEAR(std::atan2(rise, setBack), rake, 1e-12);
  if (spec.rakeAngleDeg < 90.0) {
    EXPECT_GT(setBack, 0.0) << "blade must lean back";
  }
}

TEST_P(BladeGeometry, TipIsTheLowestEdgeAtTheWorkingDepth) {
  const std::vector<Vec3> corners = allVertices(facets);
  const double lowestZ =
      std::min_element(corners.begin(), corners.end(), [](const Vec3& a, const Vec3& b) { return a.z < b.z; })->z;
  EXPECT_NEAR(lowestZ, spec.surfaceHeight - spec.workingDepth, kLengthTolerance);

  // The lowest corners: the tip edge at x = tipX (at 90 deg the bottom is level, so the face's
  // bottom edge is also lowest, one thickness ahead).
  double tipEdgeX = HUGE_VAL;
  for (const Vec3& c : corners)
    if (std::abs(c.z - lowestZ) < kLengthTolerance) tipEdgeX = std::min(tipEdgeX, c.x);
  EXPECT_NEAR(tipEdgeX, spec.tipX, kLengthTolerance);

  const auto [minY, maxY] = std::minmax_element(corners.begin(), corners.end(),
                                                [](const Vec3& a, const Vec3& b) { return a.y < b.y; });
  EXPECT_NEAR(minY->y, spec.centreY - 0.5 * spec.bladeWidth, kLengthTolerance);
  EXPECT_NEAR(maxY->y, spec.centreY + 0.5 * spec.bladeWidth, kLengthTolerance);

  const soil_blade::BladeLayout layout = soil_blade::layOutBlade(spec);
  EXPECT_NEAR(layout.tip.x, spec.tipX, kLengthTolerance);
  EXPECT_NEAR(layout.tip.y, spec.centreY, kLengthTolerance);
  EXPECT_NEAR(layout.tip.z, spec.surfaceHeight - spec.workingDepth, kLengthTolerance);
}

TEST_P(BladeGeometry, FaceReachesClearanceAboveTheSurfaceAndItsWettedAreaIsBelowIt) {
  const std::vector<Facet> face = cuttingFace(facets);
  ASSERT_EQ(face.size(), 2u) << "the cutting face is one rectangle";
  const std::vector<Vec3> faceCorners = allVertices(face);
  const auto byZ = [](const Vec3& a, const Vec3& b) { return a.z < b.z; };
  const auto [faceBottom, faceTop] = std::minmax_element(faceCorners.begin(), faceCorners.end(), byZ);
  EXPECT_NEAR(faceTop->z, spec.surfaceHeight + spec.surfaceClearance, kLengthTolerance);
  const std::vector<Vec3> corners = allVertices(facets);
  EXPECT_NEAR(std::max_element(corners.begin(), corners.end(), byZ)->z, faceTop->z, kLengthTolerance)
      << "nothing of the blade sticks out above the face's top edge";

  const double rake = spec.rakeAngleDeg * kPi / 180.0;
  const double wettedSlope = (spec.surfaceHeight - faceBottom->z) / std::sin(rake);
  EXPECT_NEAR(soil_blade::layOutBlade(spec).wettedFaceArea, spec.bladeWidth * wettedSlope, 1e-12);
}

// A self-contained reader of the ASCII STL grammar, so the writer is checked by an independent parser.
std::vector<Facet> parseAsciiStl(std::istream& in, std::string& solidName) {
  std::vector<Facet> facets;
  std::string word;
  const auto expectWord = [&in, &word](const char* wanted) {
    if (!(in >> word) || word != wanted) throw std::runtime_error(std::string("expected ") + wanted + ", got " + word);
  };
  const auto readVec = [&in]() {
    Vec3 v;
    if (!(in >> v.x >> v.y >> v.z)) throw std::runtime_error("expected three numbers");
    return v;
  };
  expectWord("solid");
  in >> solidName;
  while (in >> word && word == "facet") {
    Facet facet;
    expectWord("normal");
    facet.normal = readVec();
    expectWord("outer");
    expectWord("loop");
    for (Vec3& vertex : facet.vertices) {
      expectWord("vertex");
      vertex = readVec();
    }
    expectWord("endloop");
    expectWord("endfacet");
    facets.push_back(facet);
  }
  if (word != "endsolid") throw std::runtime_error("expected endsolid, got " + word);
  std::string endName;
  in >> endName;
  if (endName != solidName) throw std::runtime_error("endsolid name differs");
  return facets;
}

TEST_P(BladeGeometry, AsciiStlParsesBackToTheSameTriangles) {
  std::stringstream stl;
  soil_blade::writeAsciiStl(stl, facets, "soil_blade");
  std::string solidName;
  const std::vector<Facet> reread = parseAsciiStl(stl, solidName);
  EXPECT_EQ(solidName, "soil_blade");
  ASSERT_EQ(reread.size(), facets.size());
  const auto expectClose = [](const Vec3& a, const Vec3& b) {
    EXPECT_NEAR(a.x, b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
    EXPECT_NEAR(a.z, b.z, 1e-9);
  };
  for (std::size_t i = 0; i < facets.size(); ++i) {
    expectClose(reread[i].normal, facets[i].normal);
    for (int k = 0; k < 3; ++k) expectClose(reread[i].vertices[k], facets[i].vertices[k]);
  }
}

BladeSpec makeSpec(double rakeDeg, double thickness, double clearance, double surfaceZ, double tipX, double centreY) {
  BladeSpec spec;
  spec.rakeAngleDeg = rakeDeg;
  spec.bladeThickness = thickness;
  spec.surfaceClearance = clearance;
  spec.surfaceHeight = surfaceZ;
  spec.tipX = tipX;
  spec.centreY = centreY;
  return spec;
}

// The paper's tool (w 0.1 m, D 0.15 m) at its 45 deg and at other rakes, thicknesses and placements,
// including a vertical blade and a blade with zero clearance.
INSTANTIATE_TEST_SUITE_P(Rakes, BladeGeometry,
                         ::testing::Values(makeSpec(45.0, 0.01, 0.05, 0.3, 0.1, 0.0),
                                           makeSpec(30.0, 0.005, 0.02, 0.0, -0.2, 0.15),
                                           makeSpec(90.0, 0.02, 0.0, 1.25, 2.0, -0.4),
                                           makeSpec(10.0, 0.01, 0.1, -0.5, 0.0, 0.0),
                                           makeSpec(75.0, 0.03, 0.05, 0.4, 0.05, 0.25)),
                         [](const ::testing::TestParamInfo<BladeSpec>& info) {
                           return "rake" + std::to_string(static_cast<int>(info.param.rakeAngleDeg)) + "deg";
                         });

TEST(BladeSpecValidation, AcceptsTheBoundaryValues) {
  BladeSpec vertical;
  vertical.rakeAngleDeg = 90.0;
  vertical.surfaceClearance = 0.0;
  EXPECT_NO_THROW(soil_blade::bladeFacets(vertical));
}

TEST(BladeSpecValidation, RejectsInvalidInputNamingTheOption) {
  const double nan = std::nan("");
  const struct {
    const char* option;
    std::function<void(BladeSpec&)> spoil;
  } cases[] = {
      {"--width", [](BladeSpec& s) { s.bladeWidth = 0.0; }},
      {"--width", [](BladeSpec& s) { s.bladeWidth = -0.1; }},
      {"--width", [nan](BladeSpec& s) { s.bladeWidth = nan; }},
      {"--rake", [](BladeSpec& s) { s.rakeAngleDeg = 0.0; }},
      {"--rake", [](BladeSpec& s) { s.rakeAngleDeg = -45.0; }},
      {"--rake", [](BladeSpec& s) { s.rakeAngleDeg = 90.001; }},
      {"--rake", [nan](BladeSpec& s) { s.rakeAngleDeg = nan; }},
      {"--depth", [](BladeSpec& s) { s.workingDepth = 0.0; }},
      {"--depth", [](BladeSpec& s) { s.workingDepth = -0.15; }},
      {"--thickness", [](BladeSpec& s) { s.bladeThickness = 0.0; }},
      {"--thickness", [](BladeSpec& s) { s.bladeThickness = -0.01; }},
      // 0.25 m * cos 45 deg = 0.18 m > 0.15 m depth: the face would not reach into the soil.
      {"--thickness", [](BladeSpec& s) { s.bladeThickness = 0.25; }},
      {"--clearance", [](BladeSpec& s) { s.surfaceClearance = -0.01; }},
      {"--surface-z", [](BladeSpec& s) { s.surfaceHeight = HUGE_VAL; }},
      {"--tip-x", [nan](BladeSpec& s) { s.tipX = nan; }},
      {"--centre-y", [](BladeSpec& s) { s.centreY = -HUGE_VAL; }},
  };
  for (const auto& testCase : cases) {
    BladeSpec spec;
    testCase.spoil(spec);
    try {
      soil_blade::bladeFacets(spec);
      ADD_FAILURE() << testCase.option << ": invalid value accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(testCase.option), std::string::npos)
          << "message '" << error.what() << "' does not name " << testCase.option;
    }
    EXPECT_THROW(soil_blade::layOutBlade(spec), std::invalid_argument) << testCase.option;
  }
}

}  // namespace
