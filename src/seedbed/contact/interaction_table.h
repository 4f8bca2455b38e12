// InteractionTable: the materials and the contact model of every material pair, read once from the
// config at engine setup (DESIGN "contact/: material-pair table").
//
//   materials:
//     soil:  {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}  # or youngs_modulus
//     steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
//   contact:
//     plugins: [path/to/libmy_model.so]   # relative to the config file's folder
//     defaults: {model: eepa, restitution: 0.55, friction: 0.33, rolling_friction: 0.15}
//     pairs:
//       - materials: [soil, soil]
//         model: eepa                     # else defaults.model
//         restitution: 0.55               # else defaults.* (the paper's particle values)
//         params: {surface_energy: 30}    # the model's own parameters
//       - materials: [soil, steel]
//         restitution: 0.45
//
// Pairs are unordered; listing one twice is an error. A pair that is not listed has no model:
// the engine calls Require() for every pair its scene can produce, at setup, so a missing pair
// stops the run with both material names before any step. Each model is built for materials (a, b)
// = (materials[0], materials[1]) of its entry; the built-in models are symmetric in a and b, and a
// surface (plane, roller, probe) is always body b of a contact (radius_b = 0).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seedbed/contact/model.h"
#include "seedbed/contact/registry.h"
#include "seedbed/core/config.h"

namespace seedbed::contact {

class InteractionTable {
 public:
  // Reads root.materials and root.contact, loading contact.plugins into a registry of the built-in
  // models. Throws Error naming the key for bad or missing data, an unknown material or model, a
  // duplicated pair, a plugin that cannot be loaded and any unknown key below a pair's params.
  static InteractionTable FromConfig(const Config& root);
  // The same with a caller's registry (plugins are loaded into it).
  static InteractionTable FromConfig(const Config& root, ModelRegistry& registry);

  int MaterialCount() const { return static_cast<int>(materials_.size()); }
  // Index of a material by name; throws Error listing the known names.
  int MaterialIndex(std::string_view name) const;
  std::optional<int> FindMaterial(std::string_view name) const;
  const Material& GetMaterial(int index) const { return materials_.at(index); }

  // Dense index of the unordered pair {a, b}: max(a,b) (max(a,b) + 1) / 2 + min(a,b).
  static int PairIndex(int a, int b);
  int PairCount() const { return MaterialCount() * (MaterialCount() + 1) / 2; }

  // The pair's model, or nullptr when contact.pairs has no entry for it.
  const ContactModel* Model(int a, int b) const;
  const ContactModel* ModelAt(int pair_index) const { return pairs_.at(pair_index).model.get(); }
  // The pair's model; throws Error "no contact model for materials (soil, steel) ...".
  const ContactModel& Require(int a, int b) const;
  const PairCoefficients& Coefficients(int a, int b) const;

  // Largest HistorySize() of all configured models (the history store's stride).
  int MaxHistorySize() const;

 private:
  struct Pair {
    std::unique_ptr<ContactModel> model;
    PairCoefficients coefficients;
  };
  std::vector<Material> materials_;
  std::vector<Pair> pairs_;  // by PairIndex
};

}  // namespace seedbed::contact
