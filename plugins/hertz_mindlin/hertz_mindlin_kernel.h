// Hertz-Mindlin (no slip) kernels (SPEC section 3; Tsuji et al. 1992, EDEM's default model).
// Pure: templated on the scalar T, no I/O, no allocation. SI units.
//
//   f_n = (4/3) E* sqrt(R*) d^(3/2)                 Hertz normal force
//   k_t = 8 G* sqrt(R* d)                           Mindlin no-slip tangential stiffness
//   t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)          duration of an elastic impact at speed v
//
// With the EDEM damping (paper eqs. 3-5, plugins/granular/damping_kernel.h) the restitution of a
// Hertz contact depends on beta only (not on speed, masses or moduli): in the units
// L = (m* v^2 / k)^(2/5), T = L / v (k = (4/3) E* sqrt(R*)) the impact obeys
//   X'' = -X^(3/2) - sqrt(5) |beta| X^(1/4) X',   X(0) = 0, X'(0) = 1,
// and e = -X' when X returns to 0. Integrating it shows that beta = ln e / sqrt(ln^2 e + pi^2)
// gives back e itself to within the integration error (< 1e-8 for e = 0.3 ... 0.9; the physics
// test tests/physics/contact/impact_test.cc measures it), so no other restitution mapping is
// needed.
#pragma once

#include <cmath>

#include "plugins/granular/kernel_math.h"

namespace seedbed::contact::kernel {

// The Hertz force and the Mindlin stiffness from root = sqrt(R* delta), when it is known already.
template <class T>
T HertzNormalForceOfRoot(const T& youngs_eff, const T& root, const T& delta) {
  return T(4.0 / 3.0) * youngs_eff * root * delta;
}
template <class T>
T HertzNormalForce(const T& youngs_eff, const T& r_eff, const T& delta) {
  using std::sqrt;
  return HertzNormalForceOfRoot(youngs_eff, T(sqrt(r_eff) * sqrt(delta)), delta);
}

template <class T>
T MindlinTangentialStiffnessOfRoot(const T& shear_eff, const T& root) {
  return T(8) * shear_eff * root;
}
template <class T>
T MindlinTangentialStiffness(const T& shear_eff, const T& r_eff, const T& delta) {
  using std::sqrt;
  return MindlinTangentialStiffnessOfRoot(shear_eff, T(sqrt(r_eff) * sqrt(delta)));
}

inline double HertzContactDuration(double youngs_eff, double r_eff, double m_eff, double speed) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * youngs_eff * youngs_eff * speed), 0.2);
}

}  // namespace seedbed::contact::kernel
