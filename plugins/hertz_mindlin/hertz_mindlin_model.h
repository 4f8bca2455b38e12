// The built-in "hertz_mindlin" model: Hertz normal force, Mindlin no-slip tangential spring with
// Coulomb friction, EDEM damping (optionally with the exact restitution mapping) and optional
// constant-torque rolling friction. Parameters: plugins/hertz_mindlin/README.md.
#pragma once

#include "plugins/granular/granular_model.h"

namespace seedbed::contact {

class ModelRegistry;

inline constexpr GranularPreset kHertzMindlinPreset{
    "hertz_mindlin", kernel::NormalLaw::kHertz, kernel::DampingLaw::kEdem,
    kernel::TangentialLaw::kMindlin, kernel::RollingLaw::kConstantTorque};

void RegisterHertzMindlinModels(ModelRegistry& registry);

}  // namespace seedbed::contact
