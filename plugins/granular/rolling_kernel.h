// Rolling friction, EDEM "standard" constant directional torque (SPEC section 3; Ai et al. 2011,
// model A). Pure, templated on T.
//
//   tau_i = -mu_r |f_hys| R_i omega_i / |omega_i|
//
// R_i is the distance from the contact point to body i's centre of mass. The kernel gives the
// magnitude mu_r |f_hys| R_i of each body's share (ContactResult::rolling_a, rolling_b); the
// engine adds up the shares of a body and applies them against its spin, implicitly and never
// reversing it within a step (src/seedbed/dynamics/rolling_resistance.h).
#pragma once

#include <cmath>

#include "plugins/granular/kernel_math.h"

namespace seedbed::contact::kernel {

// mu_r |f_hys| R [N m]; rolling_friction: mu_r; load: f_hys [N]; arm: R [m].
template <class T>
T RollingResistance(const T& rolling_friction, const T& load, const T& arm) {
  using std::abs;
  return rolling_friction * abs(load) * arm;
}

}  // namespace seedbed::contact::kernel
