#include "plugins/linear/linear_model.h"

#include "seedbed/contact/param_checks.h"
#include "seedbed/contact/registry.h"

namespace seedbed::contact {

double ReadLinearNormalStiffness(const ParamReader& params) {
  return RequireNumberIn(params, "normal_stiffness", Above(0), kNoUpperBound);
}

double ReadLinearTangentialStiffness(const ParamReader& params, double normal_stiffness) {
  if (normal_stiffness > 0) {
    return NumberIn(params, "tangential_stiffness", 2.0 / 7.0 * normal_stiffness, AtLeast(0),
                    kNoUpperBound);
  }
  return RequireNumberIn(params, "tangential_stiffness", AtLeast(0), kNoUpperBound);
}

namespace {

std::unique_ptr<ContactModel> MakeLinear(const PairContext& context) {
  return MakeGranularModel(kLinearPreset, context);
}

}  // namespace

void RegisterLinearModels(ModelRegistry& registry) {
  registry.Add("linear",
               "linear spring-dashpot (restitution-exact damping) with Coulomb friction and "
               "optional rolling friction",
               &MakeLinear);
}

}  // namespace seedbed::contact
