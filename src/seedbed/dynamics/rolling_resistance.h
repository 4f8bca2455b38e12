// Rolling resistance applied to a body: the constant directional torque of EDEM's "standard"
// rolling friction (SPEC section 3; Ai et al. 2011, model A),
//
//   tau = -C w / |w|,   C = sum over the body's contacts of mu_r |f_hys| R_i,
//
// where the contact models report each contact's share mu_r |f_hys| R_i
// (ContactResult::rolling_a, rolling_b) and the integrator adds them up per body.
//
// It is applied implicitly, like a Coulomb limit: w is the spin the body would have at the end
// of the step under its other torques, and the torque is capped at what brings the component of
// that spin along its own direction to zero. So the torque never reverses a spin within a step,
// and a body whose other torques stay below C does not turn at all. Applied explicitly (w taken
// at the start of the step, never capped), such a body chatters about w = 0: the torque flips
// every step with an amplitude C dt / I of the spin, and the body creeps in the direction of the
// other torques at a rate proportional to dt, so a bed held by rolling resistance is weaker the
// larger the step (docs/convergence.md#time-step).
//
// For a body with principal inverse inertia D and orientation R, w = R D R^T L. The torque m along
// -u (u = w / |w|) changes the component u.w by -m dt k, k = u^T R D R^T u, so the cap is
// m <= |w| / (k dt). For a sphere (isotropic D) that stops the spin exactly.
#pragma once

#include <algorithm>
#include <cmath>

#include "seedbed/core/types.h"

namespace seedbed::dynamics {

// Below this spin [rad/s] the direction is undefined and no torque acts.
inline constexpr double kRollingSpinGuard = 1e-12;

// angular_momentum: world frame [kg m^2/s], already kicked by the other torques of the step;
// capacity C [N m]; orientation and inv_inertia (principal moments' inverses) of the body.
inline void ApplyRollingResistance(double capacity, const Quat& orientation,
                                   const Vec3& inv_inertia, double dt, Vec3& angular_momentum) {
  if (!(capacity > 0)) return;
  Vec3 w;
  double k;  // u^T R D R^T u, times |w|^2 until divided below
  if (inv_inertia.x() == inv_inertia.y() && inv_inertia.y() == inv_inertia.z()) {
    w = angular_momentum * inv_inertia.x();
    k = inv_inertia.x() * w.squaredNorm();
  } else {
    const Mat3 r = orientation.toRotationMatrix();
    const Vec3 w_body = inv_inertia.cwiseProduct(r.transpose() * angular_momentum);
    w = r * w_body;
    k = w_body.dot(inv_inertia.cwiseProduct(w_body));
  }
  const double w2 = w.squaredNorm();
  if (!(w2 > kRollingSpinGuard * kRollingSpinGuard)) return;
  const double w_norm = std::sqrt(w2);
  k /= w2;
  const double torque = std::min(capacity, w_norm / (k * dt));
  angular_momentum -= (torque * dt / w_norm) * w;
}

}  // namespace seedbed::dynamics
