// The built-in "linear" model: linear spring-dashpot normal force with restitution-exact damping,
// linear tangential spring with Coulomb friction, optional constant-torque rolling friction.
// Parameters: plugins/linear/README.md.
#pragma once

#include "plugins/granular/granular_model.h"
#include "seedbed/contact/model.h"

namespace seedbed::contact {

class ModelRegistry;

inline constexpr GranularPreset kLinearPreset{
    "linear", kernel::NormalLaw::kLinear, kernel::DampingLaw::kLinear,
    kernel::TangentialLaw::kLinear, kernel::RollingLaw::kConstantTorque};

// k_n of the linear normal law (normal_stiffness, required).
double ReadLinearNormalStiffness(const ParamReader& params);
// k_t of the linear tangential law (tangential_stiffness); defaults to (2/7) k_n when the normal
// law is linear (normal_stiffness > 0), else required.
double ReadLinearTangentialStiffness(const ParamReader& params, double normal_stiffness);

void RegisterLinearModels(ModelRegistry& registry);

}  // namespace seedbed::contact
