#include "plugins/eepa/eepa_model.h"

#include "seedbed/contact/param_checks.h"
#include "seedbed/contact/registry.h"

namespace seedbed::contact {

kernel::EepaParams<double> ReadEepaNormalParams(const ParamReader& params, double youngs_eff) {
  using kernel::EepaAdhesion;
  using kernel::EepaContactRadius;
  // Defaults: the paper's values (SPEC section 3).
  const double f0 = NumberIn(params, "pull_off_force", 0.0, kNoLowerBound, AtMost(0));
  const double lambda_p = NumberIn(params, "plasticity_ratio", 0.7, AtLeast(0), Below(1));
  const double n = NumberIn(params, "slope_exponent", 1.5, Above(0), kNoUpperBound);
  const double chi = NumberIn(params, "adhesion_exponent", 5.0, Above(0), kNoUpperBound);
  const auto adhesion = static_cast<EepaAdhesion>(
      Choice(params, "adhesion", "surface_energy", {"surface_energy", "direct"}));
  double surface_energy = 0, k_adh = 0;
  auto radius = EepaContactRadius::kIntersection;
  if (adhesion == EepaAdhesion::kSurfaceEnergy) {
    surface_energy = NumberIn(params, "surface_energy", 30.0, AtLeast(0), kNoUpperBound);
    radius = static_cast<EepaContactRadius>(
        Choice(params, "contact_radius", "intersection", {"intersection", "sqrt_r_delta_max"}));
  } else {
    k_adh = RequireNumberIn(params, "adhesion_stiffness", AtLeast(0), kNoUpperBound);
  }
  return kernel::MakeEepaParams(youngs_eff, n, lambda_p, chi, f0, surface_energy, k_adh, adhesion,
                                radius);
}

double ReadEepaTangentialMultiplier(const ParamReader& params) {
  return NumberIn(params, "tangential_stiffness_multiplier", 0.2857, AtLeast(0), kNoUpperBound);
}

namespace {

std::unique_ptr<ContactModel> MakeEepa(const PairContext& context) {
  return MakeGranularModel(kEepaPreset, context);
}

}  // namespace

void RegisterEepaModels(ModelRegistry& registry) {
  registry.Add("eepa",
               "Edinburgh elasto-plastic adhesion (EEPA) with EDEM damping, tangential spring and "
               "rolling friction",
               &MakeEepa);
}

}  // namespace seedbed::contact
