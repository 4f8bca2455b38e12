// The free parameters of a calibration: each a name, one or more config key paths of the
// scenario it sets (tied keys share one value), bounds and a scale, and the map between the
// physical values and the unit coordinates u in [0, 1] in which designs, surrogates and the
// least squares work:
//   linear:  theta = lower + (upper - lower) u
//   log:     theta = lower (upper / lower)^u         (lower > 0; for moduli, stiffnesses)
//
//   parameters:
//     - {name: surface_energy, key: contact.pairs.0.params.surface_energy, lower: 5, upper: 60}
//     - {name: shear_modulus, key: materials.soil.shear_modulus, lower: 3e5, upper: 3e6,
//        scale: log, unit: Pa}
//     - {name: friction, keys: [contact.pairs.0.friction, contact.pairs.1.friction],
//        lower: 0.1, upper: 0.8}
//
// Without a `parameters` section the five defaults of DefaultParameters() are free.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "seedbed/core/config.h"

namespace seedbed::calibration {

enum class ParameterScale { kLinear, kLog };

struct FreeParameter {
  std::string name;
  std::vector<std::string> keys;  // dotted config paths in the scenario config
  double lower = 0;
  double upper = 1;
  ParameterScale scale = ParameterScale::kLinear;
  std::string unit;  // for reports only

  double FromUnit(double u) const;
  double ToUnit(double theta) const;
  // d theta / d u at u.
  double Derivative(double u) const;
};

// The paper's five: surface energy, plasticity ratio and particle-particle friction and rolling
// friction of the (particle material, particle material) pair of `scenario` (its index in
// contact.pairs is looked up), and the particle material's shear modulus (log scale). Error if the
// scenario has no such pair.
std::vector<FreeParameter> DefaultParameters(const Config& scenario);

// Reads the `parameters` list (or the defaults when absent). Errors, before anything runs: an
// empty list, a duplicated name or key, lower >= upper, non-finite bounds, lower <= 0 on a log
// scale, an unknown scale.
std::vector<FreeParameter> ReadParameters(const Config& root, const Config& scenario);

// The --set overrides that put `theta` (physical values, one per parameter) into the scenario.
std::vector<std::string> ParameterOverrides(const std::vector<FreeParameter>& params,
                                            const Eigen::VectorXd& theta);

Eigen::VectorXd ToPhysical(const std::vector<FreeParameter>& params, const Eigen::VectorXd& u);
Eigen::VectorXd ToUnitCube(const std::vector<FreeParameter>& params, const Eigen::VectorXd& theta);

}  // namespace seedbed::calibration
