// SPDX-License-Identifier: GPL-2.0-or-later
//
// Unit tests of the tillage-tool library behind `soil-tool`: every shape a set of closed,
// consistently wound shells with outward unit normals and no sliver LIGGGHTS would refuse; placed
// at depth, front and centre; its angles and volume those asked for; bad parameters refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "tool_geometry.h"

namespace {

using soil_tool::Facet;
using soil_tool::Shape;
using soil_tool::ToolSpec;
using soil_tool::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerance = 1e-12;

Vec3 minus(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
double radians(double degrees) { return degrees * kPi / 180.0; }

double signedVolume(const std::vector<Facet>& facets) {  // divergence theorem: > 0 with outward normals
  double volume = 0.0;
  for (const Facet& f : facets) volume += dot(f.vertices[0], cross(f.vertices[1], f.vertices[2])) / 6.0;
  return volume;
}

double smallestAngleDeg(const Facet& f) {
  double smallest = 180.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = minus(f.vertices[(i + 1) % 3], f.vertices[i]), v = minus(f.vertices[(i + 2) % 3], f.vertices[i]);
    smallest = std::min(smallest, std::atan2(norm(cross(u, v)), dot(u, v)) * 180.0 / kPi);
  }
  return smallest;
}

// Every directed edge has exactly one reversed partner and none repeats: closed, consistently wound.
void expectClosedAndConsistent(const std::vector<Facet>& shell) {
  const auto key = [](const Vec3& a, const Vec3& b) {
    const auto r = [](double v) { return std::llround(v * 1e9); };
    return std::make_tuple(r(a.x), r(a.y), r(a.z), r(b.x), r(b.y), r(b.z));
  };
  std::map<decltype(key(Vec3{}, Vec3{})), int> edges;
  for (const Facet& f : shell)
    for (int i = 0; i < 3; ++i) ++edges[key(f.vertices[i], f.vertices[(i + 1) % 3])];
  for (const Facet& f : shell)
    for (int i = 0; i < 3; ++i) {
      const Vec3& a = f.vertices[i];
      const Vec3& b = f.vertices[(i + 1) % 3];
      EXPECT_EQ(edges[key(a, b)], 1) << "edge repeated in one direction";
      EXPECT_EQ(edges[key(b, a)], 1) << "edge without a reversed partner: shell not closed";
    }
}

struct Extent {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
};
Extent extent(const std::vector<Facet>& facets) {
  Extent e;
  for (const Facet& f : facets)
    for (const Vec3& v : f.vertices) {
      e.lo = {std::min(e.lo.x, v.x), std::min(e.lo.y, v.y), std::min(e.lo.z, v.z)};
      e.hi = {std::max(e.hi.x, v.x), std::max(e.hi.y, v.y), std::max(e.hi.z, v.z)};
    }
  return e;
}

// Facets whose outward normal is n (to 1e-9).
int facetsWithNormal(const std::vector<Facet>& facets, const Vec3& n) {
  return static_cast<int>(std::count_if(facets.begin(), facets.end(),
                                        [&n](const Facet& f) { return norm(minus(f.normal, n)) < 1e-9; }));
}

ToolSpec makeTool(Shape shape, double depth, double clearance, double surface, double front, double centre) {
  ToolSpec spec;
  spec.shape = shape;
  spec.placement = {depth, clearance, surface, front, centre};
  return spec;
}

class ToolShells : public ::testing::TestWithParam<ToolSpec> {
 protected:
  const ToolSpec spec = GetParam();
  const std::vector<std::vector<Facet>> shells = soil_tool::toolShells(spec);
  const std::vector<Facet> facets = soil_tool::toolFacets(spec);
};

TEST_P(ToolShells, EachShellIsClosedOutwardAndFreeOfSlivers) {
  ASSERT_FALSE(shells.empty());
  std::size_t total = 0;
  for (const auto& shell : shells) {
    expectClosedAndConsistent(shell);
    EXPECT_GT(signedVolume(shell), 0.0) << "normals point inwards";
    total += shell.size();
    for (const Facet& f : shell) {
      EXPECT_NEAR(norm(f.normal), 1.0, kTolerance);
      const Vec3 winding = cross(minus(f.vertices[1], f.vertices[0]), minus(f.vertices[2], f.vertices[0]));
      EXPECT_NEAR(dot(winding, f.normal) / norm(winding), 1.0, 1e-12) << "normal disagrees with the winding";
      // LIGGGHTS warns below 0.5 deg and refuses below 0.26 deg (its default curvature).
      EXPECT_GT(smallestAngleDeg(f), 0.5);
    }
  }
  EXPECT_EQ(total, facets.size());
}

TEST_P(ToolShells, IsPlacedAtDepthFrontCentreAndClearance) {
  const Extent e = extent(facets);
  const auto& p = spec.placement;
  EXPECT_NEAR(e.lo.z, p.surfaceHeight - p.workingDepth, kTolerance);
  EXPECT_NEAR(e.hi.z, p.surfaceHeight + p.surfaceClearance, kTolerance);
  EXPECT_NEAR(e.hi.x, p.frontX, kTolerance);
  EXPECT_NEAR(0.5 * (e.lo.y + e.hi.y), p.centreY, kTolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Library, ToolShells,
    ::testing::Values(makeTool(Shape::FlatBlade, 0.15, 0.05, 0.3, 0.1, 0.0),
                      makeTool(Shape::ChiselTine, 0.15, 0.1, 0.22, -0.01, 0.0),
                      makeTool(Shape::ChiselTine, 0.3, 0.0, 1.0, 2.0, -0.2),
                      makeTool(Shape::Sweep, 0.1, 0.05, 0.15, -0.01, 0.1),
                      makeTool(Shape::Subsoiler, 0.15, 0.1, 0.22, 0.0, 0.0),
                      makeTool(Shape::Subsoiler, 0.4, 0.2, 0.5, 0.3, 0.05)),
    [](const ::testing::TestParamInfo<ToolSpec>& info) {
      return std::string(soil_tool::shapeName(info.param.shape)) + std::to_string(info.index);
    });

TEST(ChiselTine, PointAndShankAtTheirAnglesAndVolumeOfPointAndShank) {
  ToolSpec spec = makeTool(Shape::ChiselTine, 0.15, 0.1, 0.0, 0.0, 0.0);
  spec.chisel = {0.04, 30.0, 0.12, 15.0, 0.02};
  const std::vector<Facet> facets = soil_tool::toolFacets(spec);
  const double rake = radians(30.0), lean = radians(15.0);
  EXPECT_EQ(facetsWithNormal(facets, {std::sin(rake), 0.0, std::cos(rake)}), 2) << "the point's upper face";
  EXPECT_EQ(facetsWithNormal(facets, {std::cos(lean), 0.0, std::sin(lean)}), 2) << "the shank's front face";
  EXPECT_EQ(facetsWithNormal(facets, {0.0, 0.0, -1.0}), 2) << "the flat underside";
  const Extent e = extent(facets);
  EXPECT_NEAR(e.hi.y - e.lo.y, 0.04, kTolerance);
  // Shank: a parallelogram of height H and horizontal run t / cos(lean); point: the triangle ahead of
  // the shank's foot, up to where its upper face meets the shank.
  const double height = 0.25, run = 0.02 / std::cos(lean), reach = 0.12 - run;
  const double join = reach * std::tan(rake) / (1.0 - std::tan(lean) * std::tan(rake));
  EXPECT_NEAR(signedVolume(facets), 0.04 * (height * run + 0.5 * reach * join), 1e-12);
}

TEST(Sweep, WingsAtTheWingAndLiftAnglesSpanningTheWidth) {
  ToolSpec spec = makeTool(Shape::Sweep, 0.12, 0.05, 0.0, 0.0, 0.0);
  spec.sweep.width = 0.35;
  spec.sweep.wingAngleDeg = 40.0;
  spec.sweep.liftAngleDeg = 15.0;
  const std::vector<std::vector<Facet>> shells = soil_tool::toolShells(spec);
  ASSERT_EQ(shells.size(), 2u) << "share and shank";
  const Extent e = extent(shells[0]);
  EXPECT_NEAR(e.hi.y - e.lo.y, 0.35, kTolerance);
  // Cutting edges: the share's lowest vertices, from the nose back to the wing tips at the wing angle.
  const double wing = radians(40.0), lift = radians(15.0);
  int tips = 0;
  for (const Facet& f : shells[0])
    for (const Vec3& v : f.vertices)
      if (std::abs(v.z - e.lo.z) < kTolerance && std::abs(std::abs(v.y) - 0.175) < kTolerance) {
        EXPECT_NEAR(-v.x, 0.175 / std::tan(wing), 1e-12);
        ++tips;
      }
  EXPECT_GT(tips, 0);
  // Upper surface of the right wing: rises at the lift angle, perpendicular to its cutting edge.
  const Vec3 rightWingUp{std::sin(lift) * std::sin(wing), std::sin(lift) * std::cos(wing), std::cos(lift)};
  EXPECT_EQ(facetsWithNormal(shells[0], rightWingUp), 2);
  // Share volume: two parallelogram wings of plan area chord x half-width, vertical thickness t.
  EXPECT_NEAR(signedVolume(shells[0]), spec.sweep.wingChord * 0.35 * spec.sweep.thickness, 1e-12);
}

TEST(Subsoiler, FootAtItsAngleAndBandVolumeOfTheCentreLine) {
  ToolSpec spec = makeTool(Shape::Subsoiler, 0.3, 0.1, 0.0, 0.0, 0.0);
  spec.subsoiler = {0.02, 0.03, 0.2, 20.0, 0.1};
  const std::vector<Facet> facets = soil_tool::toolFacets(spec);
  const double foot = radians(20.0);
  EXPECT_EQ(facetsWithNormal(facets, {std::sin(foot), 0.0, std::cos(foot)}), 2) << "foot's upper face";
  EXPECT_EQ(facetsWithNormal(facets, {0.0, 0.0, -1.0}), 2) << "the point's flat underside";
  // A band of thickness t along the centre line (straight, arc, foot) less the point's wedge;
  // the arc is drawn in chords, so its band is a little short of the circle's.
  const double drop = 0.2 * std::cos(foot) + 0.1 * std::sin(foot);
  const double length = (0.4 - drop) + 0.2 * (0.5 * kPi - foot) + 0.1;
  const double wedge = 0.015 / std::tan(foot);
  const double expected = 0.02 * (0.03 * length - 0.5 * 0.03 * wedge);
  EXPECT_NEAR(signedVolume(facets), expected, 0.005 * expected);
}

TEST(FlatBlade, IsSoilBladesPlateMovedToItsFront) {
  ToolSpec spec = makeTool(Shape::FlatBlade, 0.15, 0.05, 0.3, 0.2, 0.0);
  const std::vector<Facet> facets = soil_tool::toolFacets(spec);
  soil_blade::BladeSpec blade;
  blade.surfaceHeight = 0.3;
  const std::vector<Facet> plate = soil_blade::bladeFacets(blade);
  ASSERT_EQ(facets.size(), plate.size());
  const double shift = 0.2 - extent(plate).hi.x;
  for (std::size_t i = 0; i < facets.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(facets[i].vertices[k].x, plate[i].vertices[k].x + shift, kTolerance);
      EXPECT_NEAR(facets[i].vertices[k].z, plate[i].vertices[k].z, kTolerance);
    }
}

TEST(ExtrudeProfile, NonConvexProfileIsAClosedPrismOfItsArea) {
  // An L-shaped profile: area 0.03 m^2, 0.2 m wide.
  const std::vector<std::array<double, 2>> profile{{0, 0}, {0.2, 0}, {0.2, 0.1}, {0.1, 0.1}, {0.1, 0.2}, {0, 0.2}};
  const std::vector<Facet> prism = soil_tool::extrudeProfile(profile, -0.1, 0.1);
  expectClosedAndConsistent(prism);
  EXPECT_EQ(prism.size(), 2u * 4u + 2u * 6u);
  EXPECT_NEAR(signedVolume(prism), 0.03 * 0.2, 1e-15);
}

TEST(ToolValidation, RejectsBadParametersNamingTheOption) {
  const struct {
    Shape shape;
    const char* option;
    std::function<void(ToolSpec&)> spoil;
  } cases[] = {
      {Shape::ChiselTine, "--rake", [](ToolSpec& s) { s.chisel.rakeAngleDeg = 90.0; }},
      {Shape::ChiselTine, "--rake", [](ToolSpec& s) { s.chisel.rakeAngleDeg = 75.0; }},  // + lean 10 >= 80
      {Shape::ChiselTine, "--point-length", [](ToolSpec& s) { s.chisel.pointLength = 0.02; }},
      {Shape::ChiselTine, "--shank-lean", [](ToolSpec& s) { s.chisel.shankLeanDeg = -5.0; }},
      {Shape::ChiselTine, "--width", [](ToolSpec& s) { s.chisel.width = std::nan(""); }},
      {Shape::Sweep, "--wing-angle", [](ToolSpec& s) { s.sweep.wingAngleDeg = 80.0; }},
      {Shape::Sweep, "--lift-angle", [](ToolSpec& s) { s.sweep.liftAngleDeg = 50.0; }},
      {Shape::Sweep, "--shank-width", [](ToolSpec& s) { s.sweep.shankWidth = 0.4; }},
      {Shape::Sweep, "--wing-chord", [](ToolSpec& s) { s.sweep.wingChord = 0.03; }},
      {Shape::Sweep, "--thickness", [](ToolSpec& s) { s.sweep.thickness = 0.001; }},
      {Shape::Subsoiler, "--bend-radius", [](ToolSpec& s) { s.subsoiler.bendRadius = 0.01; }},
      {Shape::Subsoiler, "--foot-angle", [](ToolSpec& s) { s.subsoiler.footAngleDeg = 85.0; }},
      {Shape::Subsoiler, "--foot-length", [](ToolSpec& s) { s.subsoiler.footLength = 0.01; }},
      {Shape::Subsoiler, "--depth", [](ToolSpec& s) { s.subsoiler.bendRadius = 0.5; }},
      {Shape::FlatBlade, "--rake", [](ToolSpec& s) { s.blade.rakeAngleDeg = 0.0; }},
      {Shape::ChiselTine, "--depth", [](ToolSpec& s) { s.placement.workingDepth = 0.0; }},
      {Shape::Sweep, "--clearance", [](ToolSpec& s) { s.placement.surfaceClearance = -0.1; }},
      {Shape::Subsoiler, "--front-x", [](ToolSpec& s) { s.placement.frontX = HUGE_VAL; }},
  };
  for (const auto& c : cases) {
    ToolSpec spec;
    spec.shape = c.shape;
    c.spoil(spec);
    try {
      soil_tool::toolShells(spec);
      ADD_FAILURE() << soil_tool::shapeName(c.shape) << " " << c.option << ": bad value accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(c.option), std::string::npos)
          << "'" << error.what() << "' does not name " << c.option;
    }
  }
  EXPECT_THROW(soil_tool::shapeFromName("plough"), std::invalid_argument);
  for (const char* name : {"blade", "chisel", "sweep", "subsoiler"})
    EXPECT_STREQ(soil_tool::shapeName(soil_tool::shapeFromName(name)), name);
}

}  // namespace
