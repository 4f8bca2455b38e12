// ModelRegistry: contact-model name -> factory (DESIGN decision 5). Built-in models come from the
// table generated from plugins/*/CMakeLists.txt (builtin_models.h); plugins add theirs through
// LoadPlugin (plugin_loader.h). Not thread-safe while models are being registered; lookups are
// read-only.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "seedbed/contact/model.h"

namespace seedbed::contact {

class ModelRegistry final : public ModelRegistrar {
 public:
  struct Entry {
    std::string name;
    std::string summary;
    std::string origin;  // "built-in" or the plugin's path
    ModelFactory factory = nullptr;
  };

  // An empty registry; WithBuiltins() has every built-in model.
  ModelRegistry() = default;
  static ModelRegistry WithBuiltins();

  // ModelRegistrar. Throws Error when `name` is empty, already registered, or has no factory.
  void Add(std::string_view name, std::string_view summary, ModelFactory factory) override;

  bool Contains(std::string_view name) const;
  // The entry for `name`; throws Error "unknown contact model 'x' (known: a, b, c)".
  const Entry& Lookup(std::string_view name) const;
  // Registered names in registration order.
  std::vector<std::string> Names() const;
  const std::vector<Entry>& Entries() const { return entries_; }

  // Lookup(name).factory(context).
  std::unique_ptr<ContactModel> Create(std::string_view name, const PairContext& context) const;

  // Origin recorded for the models added until the next call (plugin_loader sets the path).
  void SetOrigin(std::string origin) { origin_ = std::move(origin); }
  // Plugin libraries loaded into this registry, by canonical path (plugin_loader skips a repeat).
  bool HasPlugin(std::string_view canonical_path) const;
  void AddPlugin(std::string canonical_path) { plugins_.push_back(std::move(canonical_path)); }

 private:
  std::vector<Entry> entries_;
  std::string origin_ = "built-in";
  std::vector<std::string> plugins_;
};

}  // namespace seedbed::contact
