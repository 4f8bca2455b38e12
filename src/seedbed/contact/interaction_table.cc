#include "seedbed/contact/interaction_table.h"

#include <algorithm>
#include <filesystem>

#include "seedbed/contact/config_params.h"
#include "seedbed/contact/param_checks.h"
#include "seedbed/contact/plugin_loader.h"

namespace seedbed::contact {

namespace {

Material ReadMaterial(const Config& materials, const std::string& name) {
  const Config m = materials.Child(name);
  Material out;
  out.name = name;
  out.density = m.RequirePositive("density");
  out.poisson_ratio = m.Require<double>("poisson_ratio");
  if (!(out.poisson_ratio > -1 && out.poisson_ratio <= 0.5)) {
    Fail(m.Origin(), ": ", m.KeyPath("poisson_ratio"), " = ", out.poisson_ratio,
         ": must be in (-1, 0.5]");
  }
  const bool has_e = m.Has("youngs_modulus"), has_g = m.Has("shear_modulus");
  if (has_e == has_g) {
    Fail(m.Origin(), ": ", m.Path(), ": give exactly one of youngs_modulus and shear_modulus",
         has_e ? " (both are set)" : "");
  }
  out.youngs_modulus = has_e ? m.RequirePositive("youngs_modulus")
                             : 2 * m.RequirePositive("shear_modulus") * (1 + out.poisson_ratio);
  return out;
}

double Coefficient(const Config& pair, std::string_view key, double default_value, bool open_zero,
                   double upper) {
  const double v = pair.Get<double>(key, default_value);
  const bool ok = (open_zero ? v > 0 : v >= 0) && v <= upper;
  if (!ok) {
    Fail(pair.Origin(), ": ", pair.KeyPath(key), " = ", v, ": must be ",
         open_zero ? StrCat("in (0, ", upper, "]") : std::string(">= 0"));
  }
  return v;
}

std::string ResolvePluginPath(const Config& root, const std::string& path) {
  namespace fs = std::filesystem;
  fs::path p(path);
  std::error_code ec;
  const fs::path origin(root.Origin());
  if (p.is_relative() && fs::is_regular_file(origin, ec)) p = origin.parent_path() / p;
  return p.string();
}

}  // namespace

InteractionTable InteractionTable::FromConfig(const Config& root) {
  ModelRegistry registry = ModelRegistry::WithBuiltins();
  return FromConfig(root, registry);
}

InteractionTable InteractionTable::FromConfig(const Config& root, ModelRegistry& registry) {
  InteractionTable table;
  const Config materials = root.Child("materials");
  for (const std::string& name : materials.Keys()) {
    table.materials_.push_back(ReadMaterial(materials, name));
  }
  if (table.materials_.empty()) Fail(root.Origin(), ": materials: no material is defined");
  table.pairs_.resize(static_cast<std::size_t>(table.PairCount()));

  const Config contact = root.Child("contact");
  const Config plugins = contact.ListOrEmpty("plugins");
  for (std::size_t i = 0; i < plugins.Size(); ++i) {
    LoadPlugin(ResolvePluginPath(root, plugins.Element(i).As<std::string>()), registry);
  }

  // Defaults: the paper's particle-particle values (SPEC section 2).
  const Config defaults = contact.ChildOrEmpty("defaults");
  const std::string default_model = defaults.Get<std::string>("model", "eepa");
  const double default_e = Coefficient(defaults, "restitution", 0.55, true, 1);
  const double default_mu = Coefficient(defaults, "friction", 0.33, false, kUnbounded);
  const double default_mu_r = Coefficient(defaults, "rolling_friction", 0.15, false, kUnbounded);

  const Config pairs = contact.List("pairs");
  std::vector<std::string> entry_of(table.pairs_.size());
  for (std::size_t i = 0; i < pairs.Size(); ++i) {
    const Config pair = pairs.Element(i);
    const Config names = pair.List("materials");
    if (names.Size() != 2) {
      Fail(pair.Origin(), ": ", pair.KeyPath("materials"), ": must list two materials, got ",
           names.Size());
    }
    int index[2];
    for (std::size_t k = 0; k < 2; ++k) {
      const std::string name = names.Element(k).As<std::string>();
      const std::optional<int> found = table.FindMaterial(name);
      if (!found) {
        std::string known;
        for (const Material& m : table.materials_) known += (known.empty() ? "" : ", ") + m.name;
        Fail(pair.Origin(), ": ", names.Path(), ".", k, " = ", name,
             ": unknown material (known: ", known, ")");
      }
      index[k] = *found;
    }
    const int slot = PairIndex(index[0], index[1]);
    if (!entry_of[slot].empty()) {
      Fail(pair.Origin(), ": ", pair.Path(), ": materials (", table.materials_[index[0]].name, ", ",
           table.materials_[index[1]].name, ") already have a contact model (", entry_of[slot],
           ")");
    }
    entry_of[slot] = pair.Path();

    const std::string model = pair.Get<std::string>("model", default_model);
    if (!registry.Contains(model)) {
      std::string known;
      for (const std::string& n : registry.Names()) known += (known.empty() ? "" : ", ") + n;
      Fail(pair.Origin(), ": ", pair.KeyPath("model"), " = ", model,
           ": unknown contact model (known: ", known, ")");
    }
    PairCoefficients coefficients;
    coefficients.restitution = Coefficient(pair, "restitution", default_e, true, 1);
    coefficients.friction = Coefficient(pair, "friction", default_mu, false, kUnbounded);
    coefficients.rolling_friction =
        Coefficient(pair, "rolling_friction", default_mu_r, false, kUnbounded);
    const Config params = pair.ChildOrEmpty("params");
    const ConfigParamReader reader(params);
    PairContext context{table.materials_[index[0]], table.materials_[index[1]], coefficients,
                        &reader};
    table.pairs_[slot] = {registry.Create(model, context), coefficients};
    params.CheckAllUsed();
  }
  return table;
}

std::optional<int> InteractionTable::FindMaterial(std::string_view name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

int InteractionTable::MaterialIndex(std::string_view name) const {
  if (const std::optional<int> i = FindMaterial(name)) return *i;
  std::string known;
  for (const Material& m : materials_) known += (known.empty() ? "" : ", ") + m.name;
  Fail("unknown material '", name, "' (known: ", known, ")");
}

int InteractionTable::PairIndex(int a, int b) {
  const int lo = std::min(a, b), hi = std::max(a, b);
  return hi * (hi + 1) / 2 + lo;
}

const ContactModel* InteractionTable::Model(int a, int b) const {
  return pairs_.at(PairIndex(a, b)).model.get();
}

const ContactModel& InteractionTable::Require(int a, int b) const {
  const ContactModel* m = Model(a, b);
  if (m == nullptr) {
    const std::string& na = materials_.at(a).name;
    const std::string& nb = materials_.at(b).name;
    Fail("no contact model for materials (", na, ", ", nb,
         "): add an entry to contact.pairs with materials: [", na, ", ", nb, "]");
  }
  return *m;
}

const PairCoefficients& InteractionTable::Coefficients(int a, int b) const {
  Require(a, b);
  return pairs_.at(PairIndex(a, b)).coefficients;
}

int InteractionTable::MaxHistorySize() const {
  int n = 0;
  for (const Pair& p : pairs_) {
    if (p.model) n = std::max(n, p.model->HistorySize());
  }
  return n;
}

}  // namespace seedbed::contact
