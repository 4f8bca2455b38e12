// Scalar helpers shared by the contact kernels. Everything here is templated on the scalar type T
// (double, or ceres::Jet for derivatives), allocation-free and header-only.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "seedbed/core/types.h"

namespace seedbed::contact::kernel {

template <class T>
using Vec3T = Eigen::Matrix<T, 3, 1>;

// An exponent p fixed for a model's lifetime. For double, p = k/2 with k in [0, 16] (n = 1.5,
// chi = 5, 2 - n = 0.5 ...) is evaluated with one sqrt and k/2 multiplications instead of pow;
// anything else (and every Jet exponent, which may carry a derivative) uses pow.
template <class T>
struct Power {
  T value{};
  int halves = -1;  // 2p when the fast path applies, else -1
};

template <class T>
Power<T> MakePower(const T& p) {
  Power<T> out;
  out.value = p;
  if constexpr (std::is_same_v<T, double>) {
    const double twice = 2 * p;
    if (twice >= 0 && twice <= 16 && twice == std::floor(twice)) {
      out.halves = static_cast<int>(twice);
    }
  }
  return out;
}

// x^p for x >= 0 (x > 0 when p.value < 1 and T is a Jet, whose derivative is infinite at 0).
template <class T>
T Pow(const T& x, const Power<T>& p) {
  using std::pow;
  using std::sqrt;
  if (p.halves < 0) return pow(x, p.value);
  T r = (p.halves & 1) ? T(sqrt(x)) : T(1);
  for (int i = 0; i < p.halves / 2; ++i) r = r * x;
  return r;
}

}  // namespace seedbed::contact::kernel
