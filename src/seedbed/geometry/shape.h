// Shapes of static and kinematic geometry, in their own local frame. Local z is the normal of a
// plane and the symmetry axis of every solid of revolution (roller, probe), so a spin about
// local z never moves the surface and the broadphase only has to follow translations.
//
// Distance() returns the signed distance from a point to the surface (> 0 outside the solid)
// and the outward unit normal at the closest surface point; inside the solid the normal is that
// of the nearest face. All shapes here are convex, so the closest point is unique except on
// medial sets, where any of the candidates is returned.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "seedbed/core/types.h"

namespace seedbed::geometry {

struct SurfaceDistance {
  double distance;  // [m], > 0 outside
  Vec3 normal;      // outward unit normal, local frame
};

// A point (r, z) of a meridian profile: radius r >= 0 from the axis, height z along it [m].
struct ProfilePoint {
  double r;
  double z;
};

class Shape {
 public:
  enum class Kind { kPlane, kInfiniteCylinder, kRevolved };

  // The half-space z <= 0 (surface z = 0, outward normal +z).
  static Shape Plane();
  // The solid r <= radius for every z.
  static Shape InfiniteCylinder(double radius);
  // A convex solid of revolution whose meridian section is the polygon through `profile`
  // (r >= 0 side, listed from the bottom of the axis to its top; the axis closes it). Throws
  // seedbed::Error if the section is not convex or has fewer than 3 points with the axis.
  static Shape Revolved(std::vector<ProfilePoint> profile);
  // Finite cylinder of `radius`, axis z, from z = -length/2 to +length/2, with flat end caps.
  static Shape Cylinder(double radius, double length);
  // Penetrometer: cone tip with its apex at the origin and full `tip_angle_rad` (30 deg for the
  // TJSD-750), widening to `radius`, then a cylindrical shaft up to height `length`.
  static Shape ConeProbe(double radius, double tip_angle_rad, double length);

  Kind kind() const { return kind_; }
  SurfaceDistance Distance(const Vec3& p) const;
  // Local-frame bounding box (infinite extents along z for the infinite cylinder, and the
  // half-space below z = 0 for planes).
  void LocalBounds(Vec3& lo, Vec3& hi) const;
  double radius() const { return radius_; }

 private:
  Shape() = default;
  Kind kind_ = Kind::kPlane;
  double radius_ = 0;
  // Closed, convex, counter-clockwise polygon in the (x = r, y = z) plane, mirrored about r = 0.
  std::vector<ProfilePoint> polygon_;
};

}  // namespace seedbed::geometry
