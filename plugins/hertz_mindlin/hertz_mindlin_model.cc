#include "plugins/hertz_mindlin/hertz_mindlin_model.h"

#include "seedbed/contact/registry.h"

namespace seedbed::contact {

namespace {

std::unique_ptr<ContactModel> MakeHertzMindlin(const PairContext& context) {
  return MakeGranularModel(kHertzMindlinPreset, context);
}

}  // namespace

void RegisterHertzMindlinModels(ModelRegistry& registry) {
  registry.Add("hertz_mindlin",
               "Hertz-Mindlin (no slip) with EDEM damping, Coulomb friction and optional rolling "
               "friction",
               &MakeHertzMindlin);
}

}  // namespace seedbed::contact
