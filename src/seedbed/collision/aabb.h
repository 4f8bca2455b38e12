// Axis-aligned bounding boxes, the currency between the neighbour list and the broadphase.
#pragma once

#include "seedbed/core/types.h"

namespace seedbed::collision {

struct Aabb {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  bool Overlaps(const Aabb& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y() &&
           lo.z() <= o.hi.z() && o.lo.z() <= hi.z();
  }
  Aabb Shifted(const Vec3& d) const { return {lo + d, hi + d}; }
};

}  // namespace seedbed::collision
