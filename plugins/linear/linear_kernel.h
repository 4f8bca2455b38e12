// Linear spring-dashpot kernels (Cundall & Strack 1979). Pure: templated on the scalar T, no I/O,
// no allocation. SI units.
//
//   f_n = k_n d - c_n (v_rel . n),   c_n = -2 beta sqrt(k_n m*)
//   f_t: incremental spring of stiffness k_t with c_t = -2 beta sqrt(k_t m*) and a Coulomb limit
//
// With beta = ln e / sqrt(ln^2 e + pi^2) the linear oscillator m* d'' + c_n d' + k_n d = 0 leaves
// the contact (d = 0 again) after pi / omega_d with exactly e times its approach speed
// (omega_d = omega_0 sqrt(1 - zeta^2), zeta = -beta): no tensile cut-off is applied, so the force
// may turn slightly attractive just before separation, as the exact restitution requires.
#pragma once

#include <cmath>

#include "plugins/granular/kernel_math.h"

namespace seedbed::contact::kernel {

template <class T>
T LinearNormalForce(const T& normal_stiffness, const T& delta) {
  return normal_stiffness * delta;
}

// Viscous coefficient [N s/m] of a linear spring k with damping ratio -beta.
template <class T>
T LinearDampingCoefficient(const T& beta, const T& stiffness, const T& m_eff) {
  using std::sqrt;
  return T(-2) * beta * sqrt(stiffness * m_eff);
}

// Half period pi sqrt(m*/k_n) of the undamped oscillator [s] (independent of the speed).
inline double LinearContactDuration(double normal_stiffness, double m_eff) {
  return kPi * std::sqrt(m_eff / normal_stiffness);
}

}  // namespace seedbed::contact::kernel
