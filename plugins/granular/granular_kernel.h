// A contact model composed of sub-models in four fixed slots, evaluated in this order (DESIGN
// decision 2, after LAMMPS granular_model):
//
//   1. normal    the elastic (hertz, linear) or hysteretic (eepa, with its adhesion) normal force
//                f_hys and the load of the Coulomb limit (f_hys, or f_hys + kadh d^chi - f0);
//   2. damping   viscous normal (and tangential) damping from the restitution: edem or linear;
//   3. tangential incremental spring with its stiffness law (mindlin, linear, eepa), damping and
//                Coulomb limit mu * load (plugins/granular/tangential_kernel.h);
//   4. rolling   constant directional torque from |f_hys| (constant_torque): its magnitude per
//                body, which the engine applies against the body's spin.
//
// The force on b is (f_hys - c_n v_n) n + f_t; the model has no torques of its own besides the
// rolling resistance (the pipeline adds the lever arms). Templated on the scalar T; the normal law
// is a template parameter and the other slots are enums fixed at creation, so the per-contact loop
// has no virtual call. Which combinations are allowed is decided when the model is created
// (granular_model.cc).
//
// History layout: [normal law's doubles (eepa: EepaHistory)] [tangential spring, 3 doubles].
#pragma once

#include <cmath>

#include "plugins/eepa/eepa_kernel.h"
#include "plugins/granular/damping_kernel.h"
#include "plugins/granular/kernel_math.h"
#include "plugins/granular/rolling_kernel.h"
#include "plugins/granular/tangential_kernel.h"
#include "plugins/hertz_mindlin/hertz_mindlin_kernel.h"
#include "plugins/linear/linear_kernel.h"

namespace seedbed::contact::kernel {

enum class NormalLaw { kHertz, kLinear, kEepa };
enum class DampingLaw { kNone, kEdem, kLinear };
enum class TangentialLaw { kNone, kMindlin, kLinear, kEepa };
enum class RollingLaw { kNone, kConstantTorque };

template <class T>
struct GranularParams {
  NormalLaw normal = NormalLaw::kHertz;
  DampingLaw damping = DampingLaw::kNone;
  TangentialLaw tangential = TangentialLaw::kNone;
  RollingLaw rolling = RollingLaw::kNone;
  T youngs_eff{};                       // E* [Pa]
  T shear_eff{};                        // G* [Pa]
  T beta{};                             // damping ratio [-], <= 0
  T edem_tangential_ratio{};            // sqrt(Kt / Kn) = sqrt(4 G* / E*) for the edem damping
  T friction{};                         // mu [-]
  T rolling_friction{};                 // mu_r [-]
  T normal_stiffness{};                 // k_n of the linear normal law [N/m]
  T tangential_stiffness{};             // k_t of the linear tangential law [N/m]
  T tangential_stiffness_multiplier{};  // xi_tm of the eepa tangential law [-]
  EepaParams<T> eepa;
  int normal_history = 0;  // doubles used by the normal law
  int history_size = 0;    // all doubles
};

// The parameters of a double model on another scalar (ceres::Jet), with zero derivatives; seed
// the derivative of a parameter afterwards (e.g. p.eepa.surface_energy.v[0] = 1).
template <class T>
GranularParams<T> ConvertParams(const GranularParams<double>& d) {
  GranularParams<T> p;
  p.normal = d.normal;
  p.damping = d.damping;
  p.tangential = d.tangential;
  p.rolling = d.rolling;
  p.youngs_eff = T(d.youngs_eff);
  p.shear_eff = T(d.shear_eff);
  p.beta = T(d.beta);
  p.edem_tangential_ratio = T(d.edem_tangential_ratio);
  p.friction = T(d.friction);
  p.rolling_friction = T(d.rolling_friction);
  p.normal_stiffness = T(d.normal_stiffness);
  p.tangential_stiffness = T(d.tangential_stiffness);
  p.tangential_stiffness_multiplier = T(d.tangential_stiffness_multiplier);
  const EepaParams<double>& e = d.eepa;
  if (d.normal == NormalLaw::kEepa) {
    p.eepa = MakeEepaParams(T(e.youngs_eff), T(e.n.value), T(e.plasticity_ratio), T(e.chi.value),
                            T(e.pull_off_force), T(e.surface_energy), T(e.adhesion_stiffness),
                            e.adhesion, e.contact_radius);
  }
  p.normal_history = d.normal_history;
  p.history_size = d.history_size;
  return p;
}

// ContactState (contact/model.h) for any scalar, for evaluating the kernel on ceres::Jet.
template <class T>
struct ContactInput {
  T overlap{};
  Vec3T<T> normal = Vec3T<T>::UnitZ();
  Vec3T<T> v_rel = Vec3T<T>::Zero();
  Vec3T<T> omega_a = Vec3T<T>::Zero();
  Vec3T<T> omega_b = Vec3T<T>::Zero();
  T arm_a{}, arm_b{}, radius_a{}, radius_b{}, r_eff{}, m_eff{}, dt{};
};

template <class T>
struct ContactOutput {
  Vec3T<T> force = Vec3T<T>::Zero();  // on b [N]
  T rolling_a{};                      // rolling resistance on a, mu_r |f_hys| R_a [N m]
  T rolling_b{};                      // rolling resistance on b, mu_r |f_hys| R_b [N m]
  int branch = 0;                     // the normal law's branch (eepa), else 0
  bool sliding = false;               // the tangential spring is at the Coulomb limit
};

// One contact. `State` is ContactState (T = double) or ContactInput<T>; `history` holds
// p.history_size values. An overlap <= 0 returns zero and resets the history (separation).
template <NormalLaw N, class T, class State>
ContactOutput<T> EvaluateGranular(const GranularParams<T>& p, const State& c, T* history) {
  using std::abs;
  using std::sqrt;
  ContactOutput<T> out;
  const T delta = c.overlap;
  if (!(delta > T(0))) {
    for (int i = 0; i < p.history_size; ++i) history[i] = T(0);
    return out;
  }

  // The square roots of R* and delta are taken once and shared by the normal law, the tangential
  // stiffness and the damping: Hertz needs sqrt(R* delta) three times, EEPA with n = 3/2 sqrt(R*)
  // for k1 and sqrt(delta) for delta^n, delta^(n-1) and the damping stiffness.
  T sqrt_r(0), sqrt_d(0), sqrt_rd(0);  // sqrt(R*), sqrt(delta), sqrt(R* delta)
  if (N != NormalLaw::kLinear || p.damping == DampingLaw::kEdem ||
      p.tangential == TangentialLaw::kMindlin) {
    sqrt_r = sqrt(T(c.r_eff));
    sqrt_d = sqrt(delta);
    sqrt_rd = sqrt_r * sqrt_d;
  }

  // 1. Normal force and the load of the Coulomb limit.
  T f_hys, load;
  [[maybe_unused]] T k1, delta_n1;  // eepa: k1 and delta^(n-1)
  if constexpr (N == NormalLaw::kHertz) {
    f_hys = HertzNormalForceOfRoot(p.youngs_eff, sqrt_rd, delta);
    load = f_hys;
  } else if constexpr (N == NormalLaw::kLinear) {
    f_hys = LinearNormalForce(p.normal_stiffness, delta);
    load = f_hys;
  } else {
    EepaHistory<T> h{history[0], history[1], history[2]};
    T delta_n;
    if (p.eepa.n.halves == 3) {  // n = 3/2, the paper's value: k1 = (4/3) E* sqrt(R*)
      k1 = EepaK1OfPower(p.eepa, sqrt_r);
      delta_n1 = sqrt_d;
      delta_n = delta * sqrt_d;
    } else {
      k1 = EepaK1(p.eepa, T(c.r_eff));
      delta_n1 = Pow(delta, p.eepa.n_minus_one);
      delta_n = delta_n1 * delta;
    }
    const EepaNormalResult<T> r = EepaNormalFromPower(p.eepa, k1, delta, delta_n, T(c.radius_a),
                                                      T(c.radius_b), T(c.r_eff), h);
    history[0] = h.delta_max;
    history[1] = h.delta_p_n;
    history[2] = h.k_adh;
    f_hys = r.force;
    load = r.coulomb_load;
    out.branch = r.branch;
  }

  // Tangential stiffness (slot 3), needed first by the linear damping.
  T k_t(0);
  if (p.tangential == TangentialLaw::kMindlin) {
    k_t = MindlinTangentialStiffnessOfRoot(p.shear_eff, sqrt_rd);
  } else if (p.tangential == TangentialLaw::kLinear) {
    k_t = p.tangential_stiffness;
  } else if constexpr (N == NormalLaw::kEepa) {
    if (p.tangential == TangentialLaw::kEepa) {
      k_t = EepaTangentialStiffnessOfPower(p.eepa, k1, delta_n1, p.tangential_stiffness_multiplier);
    }
  }

  // 2. Damping coefficients.
  const T v_n = c.v_rel.dot(c.normal);
  const Vec3T<T> v_t = c.v_rel - v_n * c.normal;
  T c_n(0), c_t(0);
  if (p.damping == DampingLaw::kEdem) {
    c_n = EdemDampingCoefficient(p.beta, T(T(2) * p.youngs_eff * sqrt_rd), T(c.m_eff));
    c_t = c_n * p.edem_tangential_ratio;
  } else if (p.damping == DampingLaw::kLinear) {
    c_n = LinearDampingCoefficient(p.beta, p.normal_stiffness, T(c.m_eff));
    if (p.tangential != TangentialLaw::kNone) {
      c_t = LinearDampingCoefficient(p.beta, k_t, T(c.m_eff));
    }
  }
  out.force = (f_hys - c_n * v_n) * c.normal;

  // 3. Tangential spring, damping and Coulomb limit.
  if (p.tangential != TangentialLaw::kNone) {
    const TangentialResult<T> t =
        IncrementalSpring(Vec3T<T>(c.normal), v_t, T(c.dt), k_t, c_t, T(p.friction * abs(load)),
                          history + p.normal_history);
    out.force += t.force;
    out.sliding = t.sliding;
  }

  // 4. Rolling resistance.
  if (p.rolling == RollingLaw::kConstantTorque) {
    out.rolling_a = RollingResistance(p.rolling_friction, f_hys, T(c.arm_a));
    out.rolling_b = RollingResistance(p.rolling_friction, f_hys, T(c.arm_b));
  }
  return out;
}

// Elastic energy [J] stored in one contact after its evaluation this step: the normal spring
// integrated along its unloading path down to zero force (Hertz: 2/5 f delta; linear:
// k delta^2 / 2; EEPA: the k2 line from the zero-force overlap s_z, s_z^n = dp^n - f0 / k2, up to
// delta) plus the tangential spring |f_ts|^2 / (2 k_t).
template <NormalLaw N, class State>
double StoredEnergyGranular(const GranularParams<double>& p, const State& c) {
  const double delta = c.overlap;
  if (!(delta > 0)) return 0;
  const double* history = c.history;
  double energy = 0;
  [[maybe_unused]] double k1 = 0;
  if constexpr (N == NormalLaw::kHertz) {
    energy = 0.4 * HertzNormalForce(p.youngs_eff, c.r_eff, delta) * delta;
  } else if constexpr (N == NormalLaw::kLinear) {
    energy = 0.5 * p.normal_stiffness * delta * delta;
  } else {
    const auto& e = p.eepa;
    k1 = EepaK1(e, c.r_eff);
    const double k2 = k1 * e.inv_one_minus_lambda;
    const double n = e.n.value;
    const double dp_n = history[1];
    const double sz_n = std::max(0.0, dp_n - e.pull_off_force / k2);
    const double sz = std::pow(sz_n, 1 / n);
    energy = (e.pull_off_force - k2 * dp_n) * (delta - sz) +
             k2 * (std::pow(delta, n + 1) - sz * sz_n) / (n + 1);
  }
  double k_t = 0;
  if (p.tangential == TangentialLaw::kMindlin) {
    k_t = MindlinTangentialStiffness(p.shear_eff, c.r_eff, delta);
  } else if (p.tangential == TangentialLaw::kLinear) {
    k_t = p.tangential_stiffness;
  } else if constexpr (N == NormalLaw::kEepa) {
    if (p.tangential == TangentialLaw::kEepa) {
      k_t = EepaTangentialStiffness(p.eepa, k1, delta, p.tangential_stiffness_multiplier);
    }
  }
  if (k_t > 0) {
    const double* spring = history + p.normal_history;
    energy += (spring[0] * spring[0] + spring[1] * spring[1] + spring[2] * spring[2]) / (2 * k_t);
  }
  return energy;
}

// The same with the normal law chosen at run time (tests, Jet evaluation).
template <class T, class State>
ContactOutput<T> EvaluateGranular(const GranularParams<T>& p, const State& c, T* history) {
  switch (p.normal) {
    case NormalLaw::kHertz:
      return EvaluateGranular<NormalLaw::kHertz>(p, c, history);
    case NormalLaw::kLinear:
      return EvaluateGranular<NormalLaw::kLinear>(p, c, history);
    case NormalLaw::kEepa:
      break;
  }
  return EvaluateGranular<NormalLaw::kEepa>(p, c, history);
}

}  // namespace seedbed::contact::kernel
