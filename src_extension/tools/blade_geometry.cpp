// SPDX-License-Identifier: GPL-2.0-or-later
#include "blade_geometry.h"

#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace soil_blade {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

double rakeRadians(const BladeSpec& spec) { return spec.rakeAngleDeg * kPi / 180.0; }

Vec3 unit(const Vec3& a) {
  const double length = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  return (1.0 / length) * a;
}

// Rectangle p, p+e1, p+e1+e2, p+e2 as two triangles whose winding and normal follow e1 x e2.
void appendQuad(std::vector<Facet>& facets, const Vec3& p, const Vec3& e1, const Vec3& e2) {
  const Vec3 normal = unit(cross(e1, e2));
  facets.push_back({normal, {p, p + e1, p + e1 + e2}});
  facets.push_back({normal, {p, p + e1 + e2, p + e2}});
}

}  // namespace

void requireOption(bool ok, const char* option, const std::string& validRange, double value) {
  if (ok) return;
  std::ostringstream message;
  message << option << " must be " << validRange << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}

Vec3 windingNormal(const Vec3& a, const Vec3& b, const Vec3& c) { return unit(cross(b - a, c - a)); }

void validate(const BladeSpec& spec) {
  const struct {
    const char* option;
    double value;
  } placements[] = {{"--surface-z", spec.surfaceHeight}, {"--tip-x", spec.tipX}, {"--centre-y", spec.centreY}};
  for (const auto& placement : placements)
    requireOption(std::isfinite(placement.value), placement.option, "finite, in m", placement.value);

  // NaN fails every comparison below; isfinite also rules out infinite lengths.
  requireOption(spec.bladeWidth > 0.0 && std::isfinite(spec.bladeWidth), "--width", "> 0 m", spec.bladeWidth);
  requireOption(spec.rakeAngleDeg > 0.0 && spec.rakeAngleDeg <= 90.0, "--rake", "in (0, 90] deg", spec.rakeAngleDeg);
  requireOption(spec.workingDepth > 0.0 && std::isfinite(spec.workingDepth), "--depth", "> 0 m", spec.workingDepth);
  requireOption(spec.bladeThickness > 0.0 && std::isfinite(spec.bladeThickness), "--thickness", "> 0 m",
          spec.bladeThickness);
  requireOption(spec.surfaceClearance >= 0.0 && std::isfinite(spec.surfaceClearance), "--clearance", ">= 0 m",
          spec.surfaceClearance);

  // The tip is the back edge, so the face's bottom edge rides thickness*cos(rake) higher and must
  // still be in the soil for the face to cut.
  const double cosRake = std::cos(rakeRadians(spec));
  std::ostringstream thicknessLimit;
  thicknessLimit << "< depth / cos(rake) = " << spec.workingDepth / cosRake
                 << " m so that the cutting face reaches below the soil surface";
  requireOption(spec.bladeThickness * cosRake < spec.workingDepth, "--thickness", thicknessLimit.str(),
          spec.bladeThickness);
}

BladeLayout layOutBlade(const BladeSpec& spec) {
  validate(spec);
  const double rake = rakeRadians(spec);
  const Vec3 faceNormal{std::sin(rake), 0.0, std::cos(rake)};

  BladeLayout layout;
  layout.tip = {spec.tipX, spec.centreY, spec.surfaceHeight - spec.workingDepth};
  layout.cuttingEdge = layout.tip + spec.bladeThickness * faceNormal;
  layout.faceNormal = faceNormal;
  // Face top edge at surface + clearance.
  const double edgeDepth = spec.surfaceHeight - layout.cuttingEdge.z;
  layout.faceLength = (edgeDepth + spec.surfaceClearance) / std::sin(rake);
  layout.wettedFaceArea = spec.bladeWidth * edgeDepth / std::sin(rake);
  return layout;
}

std::vector<Facet> bladeFacets(const BladeSpec& spec) {
  const BladeLayout layout = layOutBlade(spec);
  const double rake = rakeRadians(spec);

  // Right-handed box edges from the face's bottom corner at -y: up the face slope, across the width,
  // and back into the plate (upSlope x across = -faceNormal), so each pair's cross product points out.
  const Vec3 upSlope = layout.faceLength * Vec3{-std::cos(rake), 0.0, std::sin(rake)};
  const Vec3 across{0.0, spec.bladeWidth, 0.0};
  const Vec3 intoPlate = -spec.bladeThickness * layout.faceNormal;
  const Vec3 corner = layout.cuttingEdge - 0.5 * across;

  const std::array<Vec3, 3> edges{upSlope, across, intoPlate};
  std::vector<Facet> facets;
  facets.reserve(12);
  for (int i = 0; i < 3; ++i) {
    const Vec3& first = edges[i];
    const Vec3& second = edges[(i + 1) % 3];
    const Vec3& third = edges[(i + 2) % 3];
    appendQuad(facets, corner, second, first);          // side facing -third
    appendQuad(facets, corner + third, first, second);  // side facing +third
  }
  return facets;
}

void writeAsciiStl(std::ostream& out, const std::vector<Facet>& facets, const std::string& solidName) {
  const auto oldPrecision = out.precision(15);  // round-trips sub-micrometre detail of metre-scale tools
  // Adding 0.0 turns -0 into 0, which keeps the file free of "-0" noise.
  const auto writeVec = [&out](const Vec3& v) {
    out << v.x + 0.0 << ' ' << v.y + 0.0 << ' ' << v.z + 0.0 << '\n';
  };
  out << "solid " << solidName << '\n';
  for (const Facet& facet : facets) {
    out << "  facet normal ";
    writeVec(facet.normal);
    out << "    outer loop\n";
    for (const Vec3& vertex : facet.vertices) {
      out << "      vertex ";
      writeVec(vertex);
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << solidName << '\n';
  out.precision(oldPrecision);
}

}  // namespace soil_blade
