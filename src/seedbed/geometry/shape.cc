#include "seedbed/geometry/shape.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/error.h"

namespace seedbed::geometry {

Shape Shape::Plane() {
  Shape s;
  s.kind_ = Kind::kPlane;
  return s;
}

Shape Shape::InfiniteCylinder(double radius) {
  if (!(radius > 0)) Fail("cylinder radius = ", radius, ": must be > 0");
  Shape s;
  s.kind_ = Kind::kInfiniteCylinder;
  s.radius_ = radius;
  return s;
}

Shape Shape::Revolved(std::vector<ProfilePoint> profile) {
  for (const auto& p : profile) {
    if (!(p.r >= 0) || !std::isfinite(p.r) || !std::isfinite(p.z)) {
      Fail("revolved profile point (", p.r, ", ", p.z, "): r must be >= 0 and finite");
    }
  }
  // Mirror to a closed polygon: the r >= 0 side bottom to top, then the mirror top to bottom.
  std::vector<ProfilePoint> poly;
  for (const auto& p : profile) poly.push_back(p);
  for (auto it = profile.rbegin(); it != profile.rend(); ++it) {
    if (it->r > 0) poly.push_back({-it->r, it->z});
  }
  // Counter-clockwise when walking up the r >= 0 side: the orientation must be ccw.
  if (poly.size() < 3) Fail("revolved profile: needs at least two points off the axis");
  double area2 = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    area2 += a.r * b.z - b.r * a.z;
  }
  if (!(area2 > 0)) Fail("revolved profile: list the points from the bottom of the axis upwards");
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    const auto& c = poly[(i + 2) % poly.size()];
    double cross = (b.r - a.r) * (c.z - b.z) - (b.z - a.z) * (c.r - b.r);
    if (cross < -1e-15)
      Fail("revolved profile: the section is not convex at (", b.r, ", ", b.z, ")");
  }
  Shape s;
  s.kind_ = Kind::kRevolved;
  s.polygon_ = std::move(poly);
  for (const auto& p : s.polygon_) s.radius_ = std::max(s.radius_, std::abs(p.r));
  return s;
}

Shape Shape::Cylinder(double radius, double length) {
  if (!(radius > 0)) Fail("cylinder radius = ", radius, ": must be > 0");
  if (!(length > 0)) Fail("cylinder length = ", length, ": must be > 0");
  return Revolved({{0, -length / 2}, {radius, -length / 2}, {radius, length / 2}, {0, length / 2}});
}

Shape Shape::ConeProbe(double radius, double tip_angle_rad, double length) {
  if (!(radius > 0)) Fail("probe radius = ", radius, ": must be > 0");
  if (!(tip_angle_rad > 0 && tip_angle_rad < kPi)) {
    Fail("probe tip angle = ", tip_angle_rad, " rad: must be in (0, pi)");
  }
  double cone_height = radius / std::tan(tip_angle_rad / 2);
  if (!(length > cone_height)) {
    Fail("probe length = ", length, " m: must exceed the cone height ", cone_height, " m");
  }
  return Revolved({{0, 0}, {radius, cone_height}, {radius, length}, {0, length}});
}

SurfaceDistance Shape::Distance(const Vec3& p) const {
  switch (kind_) {
    case Kind::kPlane:
      return {p.z(), Vec3::UnitZ()};
    case Kind::kInfiniteCylinder: {
      double r = std::hypot(p.x(), p.y());
      Vec3 radial = r > 0 ? Vec3(p.x() / r, p.y() / r, 0) : Vec3::UnitX();
      return {r - radius_, radial};
    }
    case Kind::kRevolved:
      break;
  }
  // 2-D signed distance in the meridian plane of p to the convex section polygon.
  const double r = std::hypot(p.x(), p.y());
  const double z = p.z();
  double best_out = std::numeric_limits<double>::infinity();
  double best_in = -std::numeric_limits<double>::infinity();
  double out_nr = 0, out_nz = 0, in_nr = 0, in_nz = 0;
  bool inside = true;
  const std::size_t n = polygon_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = polygon_[i];
    const auto& b = polygon_[(i + 1) % n];
    const double ex = b.r - a.r, ez = b.z - a.z;
    const double len = std::hypot(ex, ez);
    if (len == 0) continue;
    // Outward normal of a ccw polygon edge: (ez, -ex) / len.
    const double nr = ez / len, nz = -ex / len;
    const double plane = (r - a.r) * nr + (z - a.z) * nz;
    if (plane > 0) inside = false;
    if (plane > best_in) best_in = plane, in_nr = nr, in_nz = nz;
    // Distance to the segment.
    double t = ((r - a.r) * ex + (z - a.z) * ez) / (len * len);
    t = std::clamp(t, 0.0, 1.0);
    const double dr = r - (a.r + t * ex), dz = z - (a.z + t * ez);
    const double d = std::hypot(dr, dz);
    if (d < best_out) {
      best_out = d;
      if (d > 0) {
        out_nr = dr / d, out_nz = dz / d;
      } else {
        out_nr = nr, out_nz = nz;
      }
    }
  }
  const Vec3 radial = r > 0 ? Vec3(p.x() / r, p.y() / r, 0) : Vec3::UnitX();
  if (inside) return {best_in, in_nr * radial + in_nz * Vec3::UnitZ()};
  return {best_out, out_nr * radial + out_nz * Vec3::UnitZ()};
}

void Shape::LocalBounds(Vec3& lo, Vec3& hi) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (kind_) {
    case Kind::kPlane:
      lo = Vec3(-kInf, -kInf, -kInf);
      hi = Vec3(kInf, kInf, 0);
      return;
    case Kind::kInfiniteCylinder:
      lo = Vec3(-radius_, -radius_, -kInf);
      hi = Vec3(radius_, radius_, kInf);
      return;
    case Kind::kRevolved: {
      double zmin = kInf, zmax = -kInf;
      for (const auto& p : polygon_) zmin = std::min(zmin, p.z), zmax = std::max(zmax, p.z);
      lo = Vec3(-radius_, -radius_, zmin);
      hi = Vec3(radius_, radius_, zmax);
      return;
    }
  }
}

}  // namespace seedbed::geometry
