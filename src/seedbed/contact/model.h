// The contact-model interface (DESIGN decisions 2-5). Header-only on purpose: an out-of-tree
// plugin compiles against this file and needs no symbol from the seedbed library, so everything a
// plugin calls on the host is a pure virtual of an interface defined here.
//
// One ContactModel instance serves one material pair (particle-particle or particle-geometry).
// The pipeline hands it blocks of touching contacts; for each, the model reads and writes that
// contact's history slots and returns the force on body b and any extra torques.
//
// Conventions (all SI):
//   * the normal n points from body a to body b; overlap delta > 0 while touching;
//   * v_rel is the velocity of b's surface minus a's surface at the contact point;
//   * the force returned acts on b; a receives -force at the same point (the pipeline adds the
//     lever-arm torques (c - x_a) x F_a and (c - x_b) x F_b itself);
//   * history slots are zero when a contact first touches and are dropped when it separates.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "seedbed/core/error.h"
#include "seedbed/core/types.h"

namespace seedbed::contact {

// Bumped whenever this header (or anything a plugin sees) changes incompatibly.
inline constexpr int kPluginApiVersion = 4;

// Elastic and inertial properties of one body's material (SPEC section 2).
struct Material {
  std::string name;
  double density = 0;                                                                 // [kg/m^3]
  double youngs_modulus = 0;                                                          // E [Pa]
  double poisson_ratio = 0;                                                           // nu [-]
  double ShearModulus() const { return youngs_modulus / (2 * (1 + poisson_ratio)); }  // G [Pa]
};

// Coefficients given per material pair (SPEC section 2).
struct PairCoefficients {
  double restitution = 0.5;       // e [-], in (0, 1]
  double friction = 0.0;          // mu [-], >= 0
  double rolling_friction = 0.0;  // mu_r [-], >= 0
};

// Host-side access to a model's own parameters (the `params:` mapping of a material pair).
// Every read is recorded (unknown keys are rejected after creation) and every number is finite.
// Failures throw seedbed::Error naming the full key path.
class ParamReader {
 public:
  virtual ~ParamReader() = default;
  virtual bool Has(std::string_view name) const = 0;
  virtual double Number(std::string_view name, double default_value) const = 0;
  virtual double RequireNumber(std::string_view name) const = 0;
  virtual bool Flag(std::string_view name, bool default_value) const = 0;
  virtual std::string Text(std::string_view name, std::string_view default_value) const = 0;
  // Throws seedbed::Error: "<origin>: <path>.<name> = <value>: <why>".
  [[noreturn]] virtual void Reject(std::string_view name, std::string_view why) const = 0;
};

// Everything a model factory gets for one material pair.
struct PairContext {
  Material a;  // particle material
  Material b;  // other particle's, or the geometry's, material
  PairCoefficients coefficients;
  const ParamReader* params = nullptr;
};

// Named per-contact history (LIGGGHTS add_history_value): `size` doubles, and what a swap of the
// two bodies (a <-> b) does to them.
enum class SwapRule { kKeep, kNegate };
struct HistorySlot {
  std::string_view name;
  int size;
  SwapRule on_swap;
};

// One touching contact as the pipeline sees it.
struct ContactState {
  double overlap;   // delta [m], > 0
  Vec3 normal;      // unit, from a to b
  Vec3 v_rel;       // surface velocity of b minus a at the contact point [m/s]
  Vec3 omega_a;     // angular velocity of body a [rad/s] at the start of the step
  Vec3 omega_b;     // angular velocity of body b [rad/s] at the start of the step
  double arm_a;     // |contact point - centre of mass of a| [m]
  double arm_b;     // |contact point - centre of mass of b| [m] (0 for geometry)
  double radius_a;  // sphere radius of a [m]
  double radius_b;  // sphere radius of b [m]; 0 when b is a surface (plane, roller, probe)
  double r_eff;     // R* = Ra Rb / (Ra + Rb), or Ra against a surface [m]
  double m_eff;     // m* = ma mb / (ma + mb), or ma against geometry [kg]
  double dt;        // time step [s]
  double* history;  // HistorySize() doubles of this contact
};

// A model writes every field of every result.
struct ContactResult {
  Vec3 force;        // force on b [N]
  Vec3 torque_a;     // torque on a besides the lever arm of -force [N m]
  Vec3 torque_b;     // torque on b besides the lever arm of force [N m]
  double rolling_a;  // rolling resistance on a, mu_r |f_hys| R_a [N m] (see below)
  double rolling_b;  // rolling resistance on b, mu_r |f_hys| R_b [N m]
  int branch;        // index into BranchNames(), 0 if the model has no branches
};
// Rolling resistance is not a torque vector: the engine adds up rolling_a, rolling_b of all the
// contacts of a body and applies their sum against the body's spin, implicitly and never
// reversing it within a step (dynamics/rolling_resistance.h). A model with a rolling-resistance
// law of the constant-directional-torque kind reports its magnitude here; torque_a, torque_b are
// for other torques, which the engine applies as they are.

class ContactModel {
 public:
  virtual ~ContactModel() = default;

  // Registered name ("eepa", "hertz_mindlin", "linear", or a plugin's).
  virtual std::string_view Name() const = 0;
  // History slots in storage order; their sizes sum to HistorySize().
  virtual std::span<const HistorySlot> HistorySlots() const = 0;
  // Evaluates contacts[i] into results[i]; both spans have the same length.
  virtual void Evaluate(std::span<const ContactState> contacts,
                        std::span<ContactResult> results) const = 0;
  // Duration of a head-on elastic impact at `speed` [m/s] between bodies of R* = r_eff [m] and
  // m* = m_eff [kg], used to check the time step against the contact time.
  virtual double ContactDuration(double r_eff, double m_eff, double speed) const = 0;
  // Whether ContactResult::torque_a, torque_b can be non-zero. A model that always reports zero
  // says false, and the engine then keeps no room for them (48 bytes per contact).
  virtual bool ReportsTorques() const { return true; }
  // Names of the force-law branches reported in ContactResult::branch.
  virtual std::span<const std::string_view> BranchNames() const { return {}; }
  // Elastic energy stored in these contacts [J]: what their springs would give back if the
  // contacts were unloaded along their current unloading path. Used for the energy balance
  // (dissipated = work in - change of kinetic and potential energy - stored); it must not change
  // the history. NaN when the model cannot tell.
  virtual double StoredEnergy(std::span<const ContactState> contacts) const {
    (void)contacts;
    return std::numeric_limits<double>::quiet_NaN();
  }

  int HistorySize() const {
    int n = 0;
    for (const auto& s : HistorySlots()) n += s.size;
    return n;
  }
};

// Creates the model of one material pair from its context; throws seedbed::Error (naming the
// parameter) when a parameter is missing or out of bounds.
using ModelFactory = std::unique_ptr<ContactModel> (*)(const PairContext& context);

// Where models are registered by name. The host's ModelRegistry implements it; the built-in
// register functions and a plugin's register entry point receive it.
class ModelRegistrar {
 public:
  virtual ~ModelRegistrar() = default;
  // `summary` is one line shown by `seedbed contact --list-models`. Registering a name that is
  // already taken throws seedbed::Error naming both origins.
  virtual void Add(std::string_view name, std::string_view summary, ModelFactory factory) = 0;
};

// The two C entry points of a plugin shared library (contact/plugin_loader.h). The host reads the
// version first and refuses the library unless it equals kPluginApiVersion; only then does it call
// the register function. Define both with SEEDBED_CONTACT_PLUGIN(fn), where fn is
// `void fn(seedbed::contact::ModelRegistrar&)`.
inline constexpr const char* kPluginVersionSymbol = "seedbed_contact_plugin_api_version";
inline constexpr const char* kPluginRegisterSymbol = "seedbed_contact_plugin_register";
using PluginVersionFunction = int (*)();
using PluginRegisterFunction = void (*)(ModelRegistrar* registrar);

// Effective modulus of a pair: 1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b (SPEC section 3).
inline double EffectiveYoungs(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}
// 1/G* = 2(2 - nu_a)(1 + nu_a)/E_a + 2(2 - nu_b)(1 + nu_b)/E_b (SPEC section 3).
inline double EffectiveShear(const Material& a, const Material& b) {
  return 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}
// beta = ln e / sqrt(ln^2 e + pi^2) (paper eq. 4); 0 for e = 1.
inline double DampingBeta(double restitution) {
  double l = std::log(restitution);
  return l / std::sqrt(l * l + kPi * kPi);
}

}  // namespace seedbed::contact

// Defines a plugin's entry points (at namespace scope, once per shared library).
#define SEEDBED_CONTACT_PLUGIN(register_function)                                              \
  extern "C" __attribute__((visibility("default"))) int seedbed_contact_plugin_api_version() { \
    return ::seedbed::contact::kPluginApiVersion;                                              \
  }                                                                                            \
  extern "C" __attribute__((visibility("default"))) void seedbed_contact_plugin_register(      \
      ::seedbed::contact::ModelRegistrar* registrar) {                                         \
    register_function(*registrar);                                                             \
  }
