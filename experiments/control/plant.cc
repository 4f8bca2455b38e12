#include "experiments/control/plant.h"

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"

namespace seedbed::experiments {

void PlantRegistry::Add(const std::string& name, PlantFactory factory) {
  if (Has(name)) throw InternalError(StrCat("plant '", name, "' registered twice"));
  factories_.emplace(name, std::move(factory));
}

std::vector<std::string> PlantRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories_) names.push_back(name);
  return names;
}

std::unique_ptr<Plant> PlantRegistry::Make(const Config& plant_node) const {
  const std::string type = plant_node.Get<std::string>("type", "surrogate");
  auto it = factories_.find(type);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& name : Names()) known += (known.empty() ? "" : ", ") + name;
    Fail(plant_node.Origin(), ": ", plant_node.KeyPath("type"), " = ", type,
         ": unknown plant (known: ", known, ")");
  }
  return it->second(plant_node.ChildOrEmpty(type));
}

void Plant::WriteCheckpoint(const std::string& /*path*/,
                            const std::function<void(io::Group&)>& /*extra*/) const {
  Fail("plant '", Name(), "' cannot write checkpoints");
}

void Plant::Resume(const PlantSetup& /*setup*/, const std::string& path) {
  Fail("plant '", Name(), "' cannot resume from a checkpoint (", path, ")");
}

const PlantRegistry& BuiltinPlants() {
  static const PlantRegistry registry = [] {
    PlantRegistry r;
    RegisterBuiltinPlants(r);
    return r;
  }();
  return registry;
}

}  // namespace seedbed::experiments
