// The built-in "eepa" model: EEPA normal force with surface-energy (or direct) adhesion, EDEM
// damping, the eepa tangential spring (k_tau = xi_tm n k1 d^(n-1)) and constant-torque rolling
// friction (SPEC section 3). Parameters: plugins/eepa/README.md.
#pragma once

#include "plugins/eepa/eepa_kernel.h"
#include "plugins/granular/granular_model.h"
#include "seedbed/contact/model.h"

namespace seedbed::contact {

class ModelRegistry;

inline constexpr GranularPreset kEepaPreset{"eepa", kernel::NormalLaw::kEepa,
                                            kernel::DampingLaw::kEdem, kernel::TangentialLaw::kEepa,
                                            kernel::RollingLaw::kConstantTorque};

// The eepa normal law's parameters (pull_off_force, surface_energy, plasticity_ratio,
// slope_exponent, adhesion_exponent, adhesion, adhesion_stiffness, contact_radius), validated.
kernel::EepaParams<double> ReadEepaNormalParams(const ParamReader& params, double youngs_eff);
// The eepa tangential law's xi_tm (tangential_stiffness_multiplier).
double ReadEepaTangentialMultiplier(const ParamReader& params);

void RegisterEepaModels(ModelRegistry& registry);

}  // namespace seedbed::contact
