#include "seedbed/contact/registry.h"

#include <algorithm>

#include "seedbed/contact/builtin_models.h"

namespace seedbed::contact {

ModelRegistry ModelRegistry::WithBuiltins() {
  ModelRegistry registry;
  for (const BuiltinModel& m : BuiltinModels()) m.register_models(registry);
  return registry;
}

void ModelRegistry::Add(std::string_view name, std::string_view summary, ModelFactory factory) {
  if (name.empty()) Fail("contact model registered by ", origin_, " has an empty name");
  if (factory == nullptr) Fail("contact model '", name, "' (", origin_, ") has no factory");
  for (const Entry& e : entries_) {
    if (e.name == name) {
      Fail("contact model '", name, "' is registered twice: by ", e.origin, " and by ", origin_);
    }
  }
  entries_.push_back({std::string(name), std::string(summary), origin_, factory});
}

bool ModelRegistry::Contains(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.name == name; });
}

const ModelRegistry::Entry& ModelRegistry::Lookup(std::string_view name) const {
  for (const Entry& e : entries_) {
    if (e.name == name) return e;
  }
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  Fail("unknown contact model '", name, "' (known: ", known.empty() ? "none" : known, ")");
}

bool ModelRegistry::HasPlugin(std::string_view canonical_path) const {
  return std::find(plugins_.begin(), plugins_.end(), canonical_path) != plugins_.end();
}

std::vector<std::string> ModelRegistry::Names() const {
  std::vector<std::string> names;
  for (const Entry& e : entries_) names.push_back(e.name);
  return names;
}

std::unique_ptr<ContactModel> ModelRegistry::Create(std::string_view name,
                                                    const PairContext& context) const {
  std::unique_ptr<ContactModel> model = Lookup(name).factory(context);
  if (!model) Fail("contact model '", name, "' returned no model");
  return model;
}

}  // namespace seedbed::contact
