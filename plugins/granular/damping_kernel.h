// Normal and tangential damping, EDEM form (paper eqs. 3-5; SPEC section 3). Pure, templated on T.
//
//   f_nd = -2 sqrt(5/6) beta sqrt(Kn m*) dd/dt,   Kn   = 2 E* sqrt(R* d)
//   f_td = -2 sqrt(5/6) beta sqrt(Kt m*) v_t,     Kt   = 8 G* sqrt(R* d)
//
// beta = ln e / sqrt(ln^2 e + pi^2) <= 0 (DampingBeta in contact/model.h), so c = -2 sqrt(5/6) beta
// sqrt(K m*) >= 0. The paper's v_n,rel is the approach rate dd/dt; with this project's v_rel =
// (velocity of b) - (velocity of a) and n from a to b, dd/dt = -(v_rel . n), so the damping force
// on b is -c_n (v_rel . n) n and -c_t v_t: it always opposes the relative motion. The functions
// return the coefficients c [N s/m].
#pragma once

#include <cmath>

#include "plugins/granular/kernel_math.h"

namespace seedbed::contact::kernel {

inline constexpr double kSqrtFiveSixths = 0.91287092917527685576;  // sqrt(5/6)

// c for a contact stiffness K [N/m] and effective mass m* [kg].
template <class T>
T EdemDampingCoefficient(const T& beta, const T& stiffness, const T& m_eff) {
  using std::sqrt;
  return T(-2.0 * kSqrtFiveSixths) * beta * sqrt(stiffness * m_eff);
}

}  // namespace seedbed::contact::kernel
