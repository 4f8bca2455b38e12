// A static or kinematic body: a shape placed in the world with prescribed motion, a material,
// and a force/torque sensor that sums every contact on it each step.
//
// Frames: the shape's local frame is rotated by `orientation` (fixed) and translated to
// motion.PositionAt(t). The surface velocity at a world point c is
//   v(c) = motion.VelocityAt(t) + spin x (c - position).
#pragma once

#include <string>

#include "seedbed/core/types.h"
#include "seedbed/geometry/motion.h"
#include "seedbed/geometry/shape.h"

namespace seedbed::geometry {

// Contact force and torque on a geometry, summed over one step.
struct Wrench {
  Vec3 force = Vec3::Zero();   // [N], on the geometry
  Vec3 torque = Vec3::Zero();  // [N m], about the geometry's position
  int contacts = 0;
};

struct Geometry {
  std::string name;
  Shape shape = Shape::Plane();
  Quat orientation = Quat::Identity();  // local -> world
  Motion motion;
  int material = 0;

  // Derived each step by the world.
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();
  Wrench wrench;  // this step's contact wrench

  // Signed distance of a world point and the outward world normal.
  SurfaceDistance DistanceWorld(const Vec3& c) const {
    SurfaceDistance d = shape.Distance(rotation.transpose() * (c - position));
    d.normal = rotation * d.normal;
    return d;
  }
  Vec3 SurfaceVelocity(const Vec3& c) const { return velocity + motion.spin.cross(c - position); }
  // World direction of the shape's local z (plane normal, symmetry axis).
  Vec3 Axis() const { return rotation.col(2); }
};

}  // namespace seedbed::geometry
