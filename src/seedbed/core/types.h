// Linear-algebra vocabulary used everywhere outside collision/ (which alone sees Bullet types).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace seedbed {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace seedbed
