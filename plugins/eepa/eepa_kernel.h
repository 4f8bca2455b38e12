// EEPA (Edinburgh Elasto-Plastic Adhesion) normal force and tangential stiffness, SPEC section 3 /
// paper eq. 2 (Thakur et al. 2014; Morrissey 2013). Pure kernels: templated on the scalar T
// (double or ceres::Jet), no I/O, no allocation. Units SI throughout.
//
//   f_hys = f0 + k1 d^n                if k2 (d^n - dp^n) >= k1 d^n             (loading, virgin)
//   f_hys = f0 + k2 (d^n - dp^n)       if k1 d^n > k2 (d^n - dp^n) > -kadh d^chi
//   (unloading/reloading) f_hys = f0 - kadh d^chi            if -kadh d^chi >= k2 (d^n - dp^n)
//   (adhesive)
//
//   k1 = (4/3) E* R*^(2-n),  k2 = k1 / (1 - lambda_p).
//   On the virgin branch d_max = d and dp^n = lambda_p d_max^n, and the adhesion is recomputed from
//   the new dp: f_min = -(3/2) pi dgamma a, a the radius of the circle in which the two undeformed
//   sphere surfaces intersect at overlap dp (sphere-plane: a^2 = 2 R dp - dp^2), or a = sqrt(R*
//   d_max) (contact-radius variant); k2 (dmin^n - dp^n) = f_min - f0; kadh = (f0 - f_min) /
//   dmin^chi; kadh = 0 when dmin^n <= 0 or f_min >= f0. In the direct mode (Thakur et al. 2014)
//   kadh is a parameter. Off the virgin branch nothing changes, so reloading climbs the k2 line and
//   rejoins k1 d^n exactly at d_max (k2 (d^n - lambda_p d_max^n) >= k1 d^n  <=>  d >= d_max).
#pragma once

#include "plugins/granular/kernel_math.h"

namespace seedbed::contact::kernel {

enum class EepaAdhesion {
  kSurfaceEnergy,  // f_min from the surface energy and the plastic contact radius
  kDirect,         // kadh given (Thakur et al. 2014)
};
enum class EepaContactRadius {
  kIntersection,   // a: intersection circle of the spheres at overlap dp
  kSqrtRDeltaMax,  // a = sqrt(R* d_max)
};

// Branch indices reported in ContactResult::branch (names in EepaBranchNames()).
inline constexpr int kEepaLoading = 0;
inline constexpr int kEepaUnloading = 1;  // the k2 line, unloading or reloading
inline constexpr int kEepaAdhesive = 2;

template <class T>
struct EepaParams {
  T youngs_eff{};            // E* [Pa]
  Power<T> n;                // slope exponent n [-], > 0
  Power<T> two_minus_n;      // 2 - n, for k1
  Power<T> n_minus_one;      // n - 1, for the tangential stiffness
  Power<T> inv_n;            // 1/n, for dmin
  Power<T> chi;              // adhesive (tensile) exponent chi [-], > 0
  T plasticity_ratio{};      // lambda_p [-], in [0, 1)
  T inv_one_minus_lambda{};  // 1 / (1 - lambda_p) = k2 / k1
  T plastic_root{};          // lambda_p^(1/n) = dp / d_max
  T pull_off_force{};        // f0 [N], <= 0 (attraction)
  T surface_energy{};        // dgamma [J/m^2], >= 0 (kSurfaceEnergy)
  T adhesion_stiffness{};    // kadh [N/m^chi], >= 0 (kDirect)
  EepaAdhesion adhesion = EepaAdhesion::kSurfaceEnergy;
  EepaContactRadius contact_radius = EepaContactRadius::kIntersection;
};

template <class T>
EepaParams<T> MakeEepaParams(const T& youngs_eff, const T& n, const T& plasticity_ratio,
                             const T& chi, const T& pull_off_force, const T& surface_energy,
                             const T& adhesion_stiffness, EepaAdhesion adhesion,
                             EepaContactRadius contact_radius) {
  using std::pow;
  EepaParams<T> p;
  p.youngs_eff = youngs_eff;
  p.n = MakePower(n);
  p.two_minus_n = MakePower(T(2.0 - n));
  p.n_minus_one = MakePower(T(n - 1.0));
  p.inv_n = MakePower(T(1.0 / n));
  p.chi = MakePower(chi);
  p.plasticity_ratio = plasticity_ratio;
  p.inv_one_minus_lambda = T(1.0 / (1.0 - plasticity_ratio));
  p.plastic_root = plasticity_ratio > 0.0 ? T(pow(plasticity_ratio, T(1.0 / n))) : T(0.0);
  p.pull_off_force = pull_off_force;
  p.surface_energy = surface_energy;
  p.adhesion_stiffness = adhesion_stiffness;
  p.adhesion = adhesion;
  p.contact_radius = contact_radius;
  return p;
}

// The per-contact state, stored in three history doubles in this order (all kept on a swap).
template <class T>
struct EepaHistory {
  T delta_max{};  // largest overlap so far [m]
  T delta_p_n{};  // dp^n = lambda_p d_max^n [m^n]
  T k_adh{};      // adhesive stiffness for the current dp [N/m^chi]
};
inline constexpr int kEepaHistorySize = 3;

// k1 = (4/3) E* R*^(2-n) [N/m^n].
template <class T>
T EepaK1OfPower(const EepaParams<T>& p, const T& r_pow) {  // r_pow = R*^(2-n)
  return T(4.0 / 3.0) * p.youngs_eff * r_pow;
}
template <class T>
T EepaK1(const EepaParams<T>& p, const T& r_eff) {
  return EepaK1OfPower(p, Pow(r_eff, p.two_minus_n));
}

// a^2 for the circle in which spheres of radii ra, rb overlapping by d intersect; rb = 0 means a
// plane (a^2 = 2 ra d - d^2). Written as a product so it stays accurate for d << r:
// a^2 = d (2 rb - d) (2 ra - d) (2 ra + 2 rb - d) / (4 (ra + rb - d)^2).
template <class T>
T IntersectionRadiusSquared(const T& ra, const T& rb, const T& d) {
  if (!(rb > T(0))) return d * (T(2) * ra - d);
  const T dist = ra + rb - d;
  return d * (T(2) * rb - d) * (T(2) * ra - d) * (T(2) * (ra + rb) - d) / (T(4) * dist * dist);
}

// Adhesion for the plastic overlap of d_max (SPEC section 3). dmin = 0 and kadh = 0 when the
// guards switch the adhesive branch off; in the direct mode f_min and dmin are not defined (0).
template <class T>
struct EepaAdhesionState {
  T contact_radius{};  // a [m]
  T f_min{};           // [N]
  T delta_min{};       // [m]
  T k_adh{};           // [N/m^chi]
};

template <class T>
EepaAdhesionState<T> EepaAdhesionFor(const EepaParams<T>& p, const T& k2, const T& delta_max,
                                     const T& delta_p_n, const T& radius_a, const T& radius_b,
                                     const T& r_eff) {
  using std::sqrt;
  EepaAdhesionState<T> s;
  if (p.adhesion == EepaAdhesion::kDirect) {
    s.k_adh = p.adhesion_stiffness;
    return s;
  }
  const T a2 = p.contact_radius == EepaContactRadius::kIntersection
                   ? IntersectionRadiusSquared(radius_a, radius_b, T(p.plastic_root * delta_max))
                   : T(r_eff * delta_max);
  if (a2 > T(0)) s.contact_radius = sqrt(a2);
  s.f_min = T(-1.5 * kPi) * p.surface_energy * s.contact_radius;
  const T dmin_n = delta_p_n + (s.f_min - p.pull_off_force) / k2;
  if (!(dmin_n > T(0)) || !(s.f_min < p.pull_off_force)) return s;
  s.delta_min = Pow(dmin_n, p.inv_n);
  s.k_adh = (p.pull_off_force - s.f_min) / Pow(s.delta_min, p.chi);
  return s;
}

template <class T>
struct EepaNormalResult {
  T force{};         // f_hys [N], > 0 repulsive
  T coulomb_load{};  // f_hys + kadh d^chi - f0 >= 0: the load of the Coulomb limit [N]
  int branch = kEepaLoading;
};

// Hysteretic normal force at overlap delta > 0 (k1 = EepaK1(p, r_eff)) with delta_n = delta^n;
// updates h on the virgin branch only.
template <class T>
EepaNormalResult<T> EepaNormalFromPower(const EepaParams<T>& p, const T& k1, const T& delta,
                                        const T& delta_n, const T& radius_a, const T& radius_b,
                                        const T& r_eff, EepaHistory<T>& h) {
  const T k2 = k1 * p.inv_one_minus_lambda;
  const T virgin = k1 * delta_n;
  const T line = k2 * (delta_n - h.delta_p_n);
  if (line >= virgin) {
    h.delta_max = delta;
    h.delta_p_n = p.plasticity_ratio * delta_n;
    h.k_adh = EepaAdhesionFor(p, k2, delta, h.delta_p_n, radius_a, radius_b, r_eff).k_adh;
    return {p.pull_off_force + virgin, virgin + h.k_adh * Pow(delta, p.chi), kEepaLoading};
  }
  const T adhesive = h.k_adh * Pow(delta, p.chi);
  if (line > -adhesive) return {p.pull_off_force + line, line + adhesive, kEepaUnloading};
  return {p.pull_off_force - adhesive, T(0), kEepaAdhesive};
}

// The same computing delta^n.
template <class T>
EepaNormalResult<T> EepaNormal(const EepaParams<T>& p, const T& k1, const T& delta,
                               const T& radius_a, const T& radius_b, const T& r_eff,
                               EepaHistory<T>& h) {
  return EepaNormalFromPower(p, k1, delta, Pow(delta, p.n), radius_a, radius_b, r_eff, h);
}

// k_tau = xi_tm n k1 d^(n-1): xi_tm times the virgin-loading tangent stiffness [N/m] (SPEC
// section 3; n = 1 gives Thakur's (2/7) k1 for xi_tm = 2/7).
template <class T>
T EepaTangentialStiffnessOfPower(const EepaParams<T>& p, const T& k1, const T& delta_n1,
                                 const T& multiplier) {
  return multiplier * p.n.value * k1 * delta_n1;
}
template <class T>
T EepaTangentialStiffness(const EepaParams<T>& p, const T& k1, const T& delta,
                          const T& multiplier) {
  return EepaTangentialStiffnessOfPower(p, k1, Pow(delta, p.n_minus_one), multiplier);
}

// Duration [s] of a head-on impact at `speed` along the virgin curve and back down the k2 line to
// dp (no damping, no adhesion): the loading half is closed-form,
//   t = (d_max / v) sqrt(pi) Gamma(1 + 1/(n+1)) / Gamma(1/2 + 1/(n+1)),
// d_max = ((n+1) m v^2 / (2 k1))^(1/(n+1)); the unloading half is integrated with the midpoint rule
// after d = d_max - (d_max - dp) u^2, which removes the end-point singularity. lambda_p = 0 gives
// twice the loading half (n = 1.5: the Hertz contact time).
inline double EepaImpactDuration(const EepaParams<double>& p, double r_eff, double m_eff,
                                 double speed) {
  const double n = p.n.value;
  const double k1 = EepaK1(p, r_eff);
  const double k2 = k1 * p.inv_one_minus_lambda;
  const double d_max = std::pow((n + 1) * m_eff * speed * speed / (2 * k1), 1 / (n + 1));
  const double t_load = d_max / speed * std::sqrt(kPi) * std::tgamma(1 + 1 / (n + 1)) /
                        std::tgamma(0.5 + 1 / (n + 1));
  const double dp = p.plastic_root * d_max;
  const double dp_n = std::pow(dp, n);
  const double span = d_max - dp;
  const auto work = [&](double d) {  // integral of k2 (x^n - dp^n) dx from d to d_max
    return k2 * ((std::pow(d_max, n + 1) - std::pow(d, n + 1)) / (n + 1) - dp_n * (d_max - d));
  };
  constexpr int kSteps = 2000;
  double t_unload = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double u = (i + 0.5) / kSteps;
    const double v = std::sqrt(2 * work(d_max - span * u * u) / m_eff);
    t_unload += 2 * span * u / v / kSteps;
  }
  return t_load + t_unload;
}

}  // namespace seedbed::contact::kernel
