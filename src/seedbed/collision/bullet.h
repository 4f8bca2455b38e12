// The one place that includes Bullet. Bullet must be its double-precision build (pkg-config
// bullet-float64); conversions between Bullet and Eigen types live here and nowhere else.
#pragma once

#include <btBulletCollisionCommon.h>

#include "seedbed/core/types.h"

static_assert(sizeof(btScalar) == sizeof(double),
              "seedbed needs Bullet's double-precision build (pkg-config bullet-float64)");

namespace seedbed::collision {

inline btVector3 ToBt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Vec3 FromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
inline btQuaternion ToBt(const Quat& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
inline btTransform ToBt(const Vec3& p, const Quat& q) { return btTransform(ToBt(q), ToBt(p)); }

}  // namespace seedbed::collision
