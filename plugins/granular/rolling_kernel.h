// Rolling friction, EDEM "standard" constant directional torque (SPEC section 3; Ai et al. 2011,
// model A). Pure, templated on T.
//
//   tau_i = -mu_r |f_hys| R_i omega_i / |omega_i|
//
// R_i is the distance from the contact point to body i's centre of mass, omega_i its angular
// velocity. The torque is constant in magnitude and switches direction with omega; for
// |omega_i| <= kRollingOmegaGuard it is zero (the direction is undefined). A body whose spin
// decays to zero under this torque will, within one step, chatter about omega = 0 with an amplitude
// of mu_r |f_hys| R_i dt / I_i, as in EDEM.
#pragma once

#include <cmath>

#include "plugins/granular/kernel_math.h"

namespace seedbed::contact::kernel {

inline constexpr double kRollingOmegaGuard = 1e-12;  // [rad/s]

// magnitude: mu_r |f_hys| R_i [N m]; omega: angular velocity of the body [rad/s].
template <class T>
Vec3T<T> ConstantRollingTorque(const T& magnitude, const Vec3T<T>& omega) {
  using std::sqrt;
  const T w2 = omega.squaredNorm();
  if (!(w2 > T(kRollingOmegaGuard * kRollingOmegaGuard))) return Vec3T<T>::Zero();
  return omega * (-magnitude / sqrt(w2));
}

}  // namespace seedbed::contact::kernel
