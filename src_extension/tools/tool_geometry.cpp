// SPDX-License-Identifier: GPL-2.0-or-later
#include "tool_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace soil_tool {
namespace {

using Point = std::array<double, 2>;  // (x, z) of a side profile, or (x, y) of a plan
using soil_blade::requireOption;

constexpr double kPi = 3.14159265358979323846;
constexpr double kArcStepDeg = 7.5;  // arc segments: fine enough for a particle, coarse enough for few facets

double radians(double degrees) { return degrees * kPi / 180.0; }

Facet triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {soil_blade::windingNormal(a, b, c), {a, b, c}};
}

double cross2(const Point& o, const Point& a, const Point& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

double signedArea(const std::vector<Point>& polygon) {
  double area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % polygon.size()];
    area += 0.5 * (a[0] * b[1] - b[0] * a[1]);
  }
  return area;
}

double smallestAngle(const Point& a, const Point& b, const Point& c) {
  const auto angle = [](const Point& o, const Point& p, const Point& q) {
    const double ux = p[0] - o[0], uz = p[1] - o[1], vx = q[0] - o[0], vz = q[1] - o[1];
    return std::atan2(std::abs(ux * vz - uz * vx), ux * vx + uz * vz);
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Ear clipping of a simple counter-clockwise polygon; of the ears it takes the one whose smallest
// angle is largest, which keeps slivers (that LIGGGHTS refuses) out of long strips.
std::vector<std::array<std::size_t, 3>> triangulate(const std::vector<Point>& polygon) {
  std::vector<std::size_t> left(polygon.size());
  for (std::size_t i = 0; i < left.size(); ++i) left[i] = i;
  std::vector<std::array<std::size_t, 3>> triangles;
  while (left.size() > 3) {
    double bestAngle = -1.0;
    std::size_t best = 0;
    for (std::size_t k = 0; k < left.size(); ++k) {
      const Point& a = polygon[left[(k + left.size() - 1) % left.size()]];
      const Point& b = polygon[left[k]];
      const Point& c = polygon[left[(k + 1) % left.size()]];
      if (cross2(a, b, c) <= 0.0) continue;  // reflex or straight: not an ear
      bool empty = true;
      for (std::size_t other : left) {
        const Point& p = polygon[other];
        if (&p == &a || &p == &b || &p == &c) continue;
        if (cross2(a, b, p) >= 0.0 && cross2(b, c, p) >= 0.0 && cross2(c, a, p) >= 0.0) empty = false;
      }
      const double angle = empty ? smallestAngle(a, b, c) : -1.0;
      if (angle > bestAngle) {
        bestAngle = angle;
        best = k;
      }
    }
    if (bestAngle < 0.0) throw std::invalid_argument("the tool's profile is not a simple polygon");
    triangles.push_back({left[(best + left.size() - 1) % left.size()], left[best], left[(best + 1) % left.size()]});
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  triangles.push_back({left[0], left[1], left[2]});
  return triangles;
}

// A plate of vertical thickness over the plan triangles `bottom` (their x, y the plan, z the lower
// surface), bounded by `outline`, the plan's boundary loop through the same points.
std::vector<Facet> thickenSheet(const std::vector<std::array<Vec3, 3>>& bottom, std::vector<Vec3> outline,
                                double thickness) {
  const auto up = [thickness](const Vec3& v) { return Vec3{v.x, v.y, v.z + thickness}; };
  const auto planArea = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    return cross2({a.x, a.y}, {b.x, b.y}, {c.x, c.y});
  };
  std::vector<Facet> facets;
  for (const auto& t : bottom) {
    const bool ccw = planArea(t[0], t[1], t[2]) > 0.0;
    const Vec3& b = ccw ? t[1] : t[2];
    const Vec3& c = ccw ? t[2] : t[1];
    facets.push_back(triangle(t[0], c, b));              // lower surface, facing down
    facets.push_back(triangle(up(t[0]), up(b), up(c)));  // upper surface, facing up
  }
  double area = 0.0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec3& p = outline[i];
    const Vec3& q = outline[(i + 1) % outline.size()];
    area += 0.5 * (p.x * q.y - q.x * p.y);
  }
  if (area < 0.0) std::reverse(outline.begin(), outline.end());
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec3& p = outline[i];
    const Vec3& q = outline[(i + 1) % outline.size()];
    facets.push_back(triangle(p, q, up(q)));
    facets.push_back(triangle(p, up(q), up(p)));
  }
  return facets;
}

// Canonical frames below: lowest point at z = 0, the top at z = depth + clearance; placed afterwards.
double toolHeight(const Placement& placement) { return placement.workingDepth + placement.surfaceClearance; }

std::vector<Facet> chiselTine(const ChiselTineSpec& s, const Placement& placement) {
  requireOption(s.width > 0.0 && std::isfinite(s.width), "--width", "> 0 m", s.width);
  requireOption(s.rakeAngleDeg > 0.0 && s.rakeAngleDeg < 90.0, "--rake", "in (0, 90) deg", s.rakeAngleDeg);
  requireOption(s.shankLeanDeg >= 0.0 && s.shankLeanDeg <= 60.0, "--shank-lean", "in [0, 60] deg", s.shankLeanDeg);
  requireOption(s.shankThickness > 0.0 && std::isfinite(s.shankThickness), "--shank-thickness", "> 0 m",
                s.shankThickness);
  requireOption(s.rakeAngleDeg + s.shankLeanDeg < 80.0, "--rake",
                "< 80 deg - shank lean so that the point's upper face meets the shank", s.rakeAngleDeg);
  const double rake = radians(s.rakeAngleDeg), lean = radians(s.shankLeanDeg);
  const double shankRun = s.shankThickness / std::cos(lean);  // shank's horizontal thickness
  std::ostringstream pointLimit;
  pointLimit << "> shank thickness / cos(lean) = " << shankRun << " m so that the point reaches ahead of the shank";
  requireOption(s.pointLength > shankRun && std::isfinite(s.pointLength), "--point-length", pointLimit.str(),
                s.pointLength);
  // Nose at the origin; the point's upper face z = -x tan(rake) meets the shank's front face
  // x = -pointLength + shankRun - z tan(lean) at the height joinZ.
  const double joinZ = (s.pointLength - shankRun) * std::tan(rake) / (1.0 - std::tan(lean) * std::tan(rake));
  const double top = toolHeight(placement);
  std::ostringstream heightLimit;
  heightLimit << "> " << joinZ - placement.surfaceClearance
              << " m so that the shank rises above the point (its upper face tops out " << joinZ << " m above the nose)";
  requireOption(top > joinZ, "--depth", heightLimit.str(), placement.workingDepth);
  const double back = -s.pointLength;
  const std::vector<Point> profile{{back, 0.0},
                                   {0.0, 0.0},
                                   {back + shankRun - joinZ * std::tan(lean), joinZ},
                                   {back + shankRun - top * std::tan(lean), top},
                                   {back - top * std::tan(lean), top}};
  return extrudeProfile(profile, -0.5 * s.width, 0.5 * s.width);
}

std::vector<std::vector<Facet>> sweep(const SweepSpec& s, const Placement& placement) {
  requireOption(s.width > 0.0 && std::isfinite(s.width), "--width", "> 0 m", s.width);
  requireOption(s.wingAngleDeg >= 15.0 && s.wingAngleDeg <= 75.0, "--wing-angle", "in [15, 75] deg",
                s.wingAngleDeg);
  requireOption(s.liftAngleDeg >= 0.0 && s.liftAngleDeg <= 45.0, "--lift-angle", "in [0, 45] deg", s.liftAngleDeg);
  requireOption(s.thickness > 0.0 && std::isfinite(s.thickness), "--thickness", "> 0 m", s.thickness);
  requireOption(s.shankThickness > 0.0 && std::isfinite(s.shankThickness), "--shank-thickness", "> 0 m",
                s.shankThickness);
  requireOption(s.shankWidth > 0.0 && s.shankWidth < s.width, "--shank-width", "in (0, width) m", s.shankWidth);
  const double wing = radians(s.wingAngleDeg), lift = radians(s.liftAngleDeg);
  const double halfShank = 0.5 * s.shankWidth;
  std::ostringstream chordLimit;
  chordLimit << ">= shank thickness + shank width / tan(wing angle) = "
             << s.shankThickness + s.shankWidth / std::tan(wing) << " m so that the shank stands on the share";
  requireOption(s.wingChord >= s.shankThickness + s.shankWidth / std::tan(wing) && std::isfinite(s.wingChord),
                "--wing-chord", chordLimit.str(), s.wingChord);
  // The share's lower surface across the shank's width drops by `sideDrop`; the shank's foot lies
  // between the lower and upper surface everywhere under it.
  const double sideDrop = std::tan(lift) * std::cos(wing) * halfShank;
  std::ostringstream thicknessLimit;
  thicknessLimit << "> tan(lift) cos(wing angle) shank width / 2 = " << sideDrop << " m so that the shank's foot is inside the share";
  requireOption(s.thickness > sideDrop, "--thickness", thicknessLimit.str(), s.thickness);

  // Plan: nose at the origin, cutting edges back to the wing tips, trailing edges one chord behind.
  const double tipX = -0.5 * s.width / std::tan(wing);
  const auto lower = [&](double x, double y) {  // the lower surface rises behind the cutting edge
    return Vec3{x, y, std::tan(lift) * std::max(0.0, -(x * std::sin(wing) + std::abs(y) * std::cos(wing)))};
  };
  const Vec3 nose = lower(0.0, 0.0), centreBack = lower(-s.wingChord, 0.0);
  std::vector<std::array<Vec3, 3>> plan;
  std::vector<Vec3> outline{nose};
  for (const double side : {1.0, -1.0}) {
    const Vec3 tip = lower(tipX, side * 0.5 * s.width), tipBack = lower(tipX - s.wingChord, side * 0.5 * s.width);
    plan.push_back({nose, centreBack, tipBack});
    plan.push_back({nose, tipBack, tip});
    if (side > 0.0)
      outline.insert(outline.end(), {tip, tipBack, centreBack});
    else
      outline.insert(outline.end(), {tipBack, tip});
  }
  std::vector<std::vector<Facet>> shells{thickenSheet(plan, outline, s.thickness)};

  // The shank, centred on the share's middle chord, from inside the share to the top.
  const double front = -0.5 * (s.wingChord - s.shankThickness), rear = front - s.shankThickness;
  const auto foot = [&](double x) { return lower(x, 0.0).z + 0.5 * (s.thickness - sideDrop); };
  const double top = toolHeight(placement);
  requireOption(top > foot(rear) + s.thickness, "--depth", "deeper than the share is high", placement.workingDepth);
  shells.push_back(extrudeProfile({{rear, foot(rear)}, {front, foot(front)}, {front, top}, {rear, top}},
                                  -halfShank, halfShank));
  return shells;
}

std::vector<Facet> subsoiler(const SubsoilerSpec& s, const Placement& placement) {
  requireOption(s.width > 0.0 && std::isfinite(s.width), "--width", "> 0 m", s.width);
  requireOption(s.shankThickness > 0.0 && std::isfinite(s.shankThickness), "--shank-thickness", "> 0 m",
                s.shankThickness);
  requireOption(s.bendRadius >= s.shankThickness && std::isfinite(s.bendRadius), "--bend-radius",
                ">= shank thickness m", s.bendRadius);
  requireOption(s.footAngleDeg >= 5.0 && s.footAngleDeg <= 80.0, "--foot-angle", "in [5, 80] deg", s.footAngleDeg);
  const double foot = radians(s.footAngleDeg), half = 0.5 * s.shankThickness;
  const double wedge = half / std::tan(foot);  // the point's lower face is horizontal
  std::ostringstream footLimit;
  footLimit << "> shank thickness / (2 tan(foot angle)) = " << wedge << " m, the wedge of its point";
  requireOption(s.footLength > wedge && std::isfinite(s.footLength), "--foot-length", footLimit.str(), s.footLength);
  const double drop = s.bendRadius * std::cos(foot) + s.footLength * std::sin(foot);
  const double top = toolHeight(placement);
  std::ostringstream heightLimit;
  heightLimit << "> bend radius cos(foot angle) + foot length sin(foot angle) - clearance = "
              << drop - placement.surfaceClearance << " m so that the bend lies below the top";
  requireOption(top > drop, "--depth", heightLimit.str(), placement.workingDepth);

  // Centre line from the top down: straight to the bend, an arc turning ahead, the straight foot.
  // Each station: the point and the unit direction of travel along the line.
  struct Station {
    Point at, along;
  };
  // Nose at z = 0: the bend starts `drop` above it, about a centre bendRadius ahead.
  std::vector<Station> line{{{0.0, top}, {0.0, -1.0}}};
  const double turn = 0.5 * kPi - foot;
  const int arcSteps = std::max(1, static_cast<int>(std::ceil(turn * 180.0 / kPi / kArcStepDeg)));
  for (int k = 0; k <= arcSteps; ++k) {
    const double psi = kPi + turn * k / arcSteps;  // about the centre (bendRadius, drop)
    line.push_back({{s.bendRadius + s.bendRadius * std::cos(psi), drop + s.bendRadius * std::sin(psi)},
                    {-std::sin(psi), std::cos(psi)}});
  }
  const Point footDirection{std::cos(foot), -std::sin(foot)};
  const Point bendEnd = line.back().at;
  const Point nose{bendEnd[0] + s.footLength * footDirection[0], bendEnd[1] + s.footLength * footDirection[1]};
  const auto offset = [](const Station& station, double distance, double side) {  // side +1: left (ahead, up)
    return Point{station.at[0] - side * distance * station.along[1], station.at[1] + side * distance * station.along[0]};
  };
  const Station wedgeStart{{nose[0] - wedge * footDirection[0], nose[1] - wedge * footDirection[1]}, footDirection};
  line.push_back(wedgeStart);
  // Counter-clockwise: down the back (right) side to the point, up the front (left) side.
  std::vector<Point> profile;
  for (const Station& station : line) profile.push_back(offset(station, half, -1.0));
  profile.push_back(nose);
  for (auto station = line.rbegin(); station != line.rend(); ++station) profile.push_back(offset(*station, half, 1.0));
  if (signedArea(profile) <= 0.0) throw std::logic_error("subsoiler profile is not counter-clockwise");
  return extrudeProfile(profile, -0.5 * s.width, 0.5 * s.width);
}

void validatePlacement(const Placement& p) {
  requireOption(p.workingDepth > 0.0 && std::isfinite(p.workingDepth), "--depth", "> 0 m", p.workingDepth);
  requireOption(p.surfaceClearance >= 0.0 && std::isfinite(p.surfaceClearance), "--clearance", ">= 0 m",
                p.surfaceClearance);
  const struct {
    const char* option;
    double value;
  } finite[] = {{"--surface-z", p.surfaceHeight}, {"--front-x", p.frontX}, {"--centre-y", p.centreY}};
  for (const auto& value : finite) requireOption(std::isfinite(value.value), value.option, "finite, in m", value.value);
}

// Moves the canonical shells: lowest point to the working depth, foremost point to frontX, the
// middle of the lateral extent to centreY.
void place(std::vector<std::vector<Facet>>& shells, const Placement& p) {
  double lowZ = std::numeric_limits<double>::max(), frontX = -lowZ, loY = lowZ, hiY = -lowZ;
  for (const auto& shell : shells)
    for (const Facet& facet : shell)
      for (const Vec3& v : facet.vertices) {
        lowZ = std::min(lowZ, v.z);
        frontX = std::max(frontX, v.x);
        loY = std::min(loY, v.y);
        hiY = std::max(hiY, v.y);
      }
  const Vec3 shift{p.frontX - frontX, p.centreY - 0.5 * (loY + hiY), p.surfaceHeight - p.workingDepth - lowZ};
  for (auto& shell : shells)
    for (Facet& facet : shell)
      for (Vec3& v : facet.vertices) v = {v.x + shift.x, v.y + shift.y, v.z + shift.z};
}

}  // namespace

std::vector<Facet> extrudeProfile(const std::vector<Point>& profile, double y0, double y1) {
  const auto at = [&profile](std::size_t i, double y) { return Vec3{profile[i][0], y, profile[i][1]}; };
  std::vector<Facet> facets;
  for (const auto& t : triangulate(profile)) {
    facets.push_back(triangle(at(t[0], y0), at(t[1], y0), at(t[2], y0)));  // counter-clockwise in (x, z): faces -y
    facets.push_back(triangle(at(t[0], y1), at(t[2], y1), at(t[1], y1)));
  }
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const std::size_t j = (i + 1) % profile.size();
    facets.push_back(triangle(at(i, y0), at(i, y1), at(j, y1)));
    facets.push_back(triangle(at(i, y0), at(j, y1), at(j, y0)));
  }
  return facets;
}

Shape shapeFromName(const std::string& name) {
  for (Shape shape : {Shape::FlatBlade, Shape::ChiselTine, Shape::Sweep, Shape::Subsoiler})
    if (name == shapeName(shape)) return shape;
  throw std::invalid_argument("unknown tool shape '" + name + "' (valid: blade, chisel, sweep, subsoiler)");
}

const char* shapeName(Shape shape) {
  switch (shape) {
    case Shape::FlatBlade: return "blade";
    case Shape::ChiselTine: return "chisel";
    case Shape::Sweep: return "sweep";
    case Shape::Subsoiler: return "subsoiler";
  }
  return "";
}

std::vector<Parameter> parameters(ToolSpec& spec) {
  std::vector<Parameter> list;
  switch (spec.shape) {
    case Shape::FlatBlade:
      list = {{"--width", "blade width, lateral, m; > 0", &spec.blade.width},
              {"--rake", "cutting face to the horizontal, deg; in (0, 90]", &spec.blade.rakeAngleDeg},
              {"--thickness", "plate thickness, m; > 0 and thickness cos(rake) < depth", &spec.blade.thickness}};
      break;
    case Shape::ChiselTine:
      list = {{"--width", "tine width, lateral, m; > 0", &spec.chisel.width},
              {"--rake", "point's upper face to the horizontal, deg; in (0, 90), rake + shank lean < 80",
               &spec.chisel.rakeAngleDeg},
              {"--point-length", "nose to the shank's back face, along travel, m; > shank thickness / cos(lean)",
               &spec.chisel.pointLength},
              {"--shank-lean", "shank from the vertical, its top behind its foot, deg; in [0, 60]",
               &spec.chisel.shankLeanDeg},
              {"--shank-thickness", "shank thickness normal to its faces, m; > 0", &spec.chisel.shankThickness}};
      break;
    case Shape::Sweep:
      list = {{"--width", "span of the wing tips, lateral, m; > shank width", &spec.sweep.width},
              {"--wing-angle", "each cutting edge to the direction of travel, deg; in [15, 75]",
               &spec.sweep.wingAngleDeg},
              {"--lift-angle", "wing surface to the horizontal, rising behind the edge, deg; in [0, 45]",
               &spec.sweep.liftAngleDeg},
              {"--wing-chord", "cutting edge to trailing edge along travel, m; >= shank thickness + "
               "shank width / tan(wing angle)", &spec.sweep.wingChord},
              {"--thickness", "share plate thickness, vertical, m; > 0", &spec.sweep.thickness},
              {"--shank-width", "shank width, lateral, m; in (0, width)", &spec.sweep.shankWidth},
              {"--shank-thickness", "shank thickness along travel, m; > 0", &spec.sweep.shankThickness}};
      break;
    case Shape::Subsoiler:
      list = {{"--width", "shank and foot width, lateral, m; > 0", &spec.subsoiler.width},
              {"--shank-thickness", "shank thickness normal to its faces, m; > 0", &spec.subsoiler.shankThickness},
              {"--bend-radius", "radius of the shank's centre line in the bend, m; >= shank thickness",
               &spec.subsoiler.bendRadius},
              {"--foot-angle", "foot below the horizontal, pointing ahead, deg; in [5, 80]",
               &spec.subsoiler.footAngleDeg},
              {"--foot-length", "straight foot after the bend, m; longer than its point's wedge",
               &spec.subsoiler.footLength}};
      break;
  }
  list.insert(list.end(),
              {{"--depth", "working depth of the lowest point below the surface, m; > 0", &spec.placement.workingDepth},
               {"--clearance", "top of the tool above the surface, m; >= 0", &spec.placement.surfaceClearance},
               {"--surface-z", "height z of the undisturbed soil surface, m", &spec.placement.surfaceHeight},
               {"--front-x", "x of the tool's foremost point, m", &spec.placement.frontX},
               {"--centre-y", "y of the tool's mid-width, m", &spec.placement.centreY}});
  return list;
}

std::vector<std::vector<Facet>> toolShells(const ToolSpec& spec) {
  validatePlacement(spec.placement);
  std::vector<std::vector<Facet>> shells;
  switch (spec.shape) {
    case Shape::FlatBlade: {
      soil_blade::BladeSpec blade;
      blade.bladeWidth = spec.blade.width;
      blade.rakeAngleDeg = spec.blade.rakeAngleDeg;
      blade.bladeThickness = spec.blade.thickness;
      blade.workingDepth = spec.placement.workingDepth;
      blade.surfaceClearance = spec.placement.surfaceClearance;
      shells.push_back(soil_blade::bladeFacets(blade));
      break;
    }
    case Shape::ChiselTine: shells.push_back(chiselTine(spec.chisel, spec.placement)); break;
    case Shape::Sweep: shells = sweep(spec.sweep, spec.placement); break;
    case Shape::Subsoiler: shells.push_back(subsoiler(spec.subsoiler, spec.placement)); break;
  }
  place(shells, spec.placement);
  return shells;
}

std::vector<Facet> toolFacets(const ToolSpec& spec) {
  std::vector<Facet> facets;
  for (const auto& shell : toolShells(spec)) facets.insert(facets.end(), shell.begin(), shell.end());
  return facets;
}

}  // namespace soil_tool
