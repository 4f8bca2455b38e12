// Incremental tangential spring with damping and a Coulomb limit (paper eqs. 6-11; SPEC section 3;
// the tangential "history" model of LIGGGHTS/LAMMPS). Pure, templated on T, allocation-free.
//
// The spring f_ts (force on b, 3 history doubles, negated on a swap a <-> b) is updated per step:
//   1. rotate: project the stored spring onto the current tangent plane (normal n) and rescale it
//      to its old length, so a spinning or rolling contact carries its spring along;
//   2. increment: f_ts <- f_ts - k_t v_t dt   (v_t dt: the tangential displacement of b relative
//      to a in this step);
//   3. limit: with f_t = f_ts - c_t v_t and the limit F = mu * load,
//        |f_ts| >= F  ->  sliding: the spring is scaled back to |f_ts| = F and f_t = f_ts
//                        (the damper carries no force while the spring slips, as in LIGGGHTS);
//        |f_t| > F    ->  f_t is capped at F along its direction (the spring is kept);
//      so |f_t| <= F always.
#pragma once

#include <cmath>

#include "plugins/granular/kernel_math.h"

namespace seedbed::contact::kernel {

template <class T>
struct TangentialResult {
  Vec3T<T> force = Vec3T<T>::Zero();  // f_t on b [N]
  bool sliding = false;
};

// normal: unit n; v_t: tangential relative velocity [m/s]; dt [s]; stiffness k_t [N/m];
// damping c_t [N s/m]; limit F [N] >= 0; spring: the 3 history doubles [N].
template <class T>
TangentialResult<T> IncrementalSpring(const Vec3T<T>& normal, const Vec3T<T>& v_t, const T& dt,
                                      const T& stiffness, const T& damping, const T& limit,
                                      T* spring) {
  using std::sqrt;
  Vec3T<T> s(spring[0], spring[1], spring[2]);
  const T old2 = s.squaredNorm();
  if (old2 > T(0)) {
    const Vec3T<T> in_plane = s - s.dot(normal) * normal;
    const T new2 = in_plane.squaredNorm();
    s = new2 > T(0) ? Vec3T<T>(in_plane * sqrt(old2 / new2)) : Vec3T<T>(Vec3T<T>::Zero());
  }
  s -= (stiffness * dt) * v_t;

  TangentialResult<T> r;
  const T spring2 = s.squaredNorm();
  if (spring2 >= limit * limit && spring2 > T(0)) {
    s *= limit / sqrt(spring2);
    r.force = s;
    r.sliding = true;
  } else {
    r.force = s - damping * v_t;
    const T force2 = r.force.squaredNorm();
    if (force2 > limit * limit) r.force *= limit / sqrt(force2);
  }
  spring[0] = s[0];
  spring[1] = s[1];
  spring[2] = s[2];
  return r;
}

}  // namespace seedbed::contact::kernel
