// GranularModel: the ContactModel behind the built-in "eepa", "hertz_mindlin" and "linear" models.
// It reads the slot choices and every sub-model's parameters once, checks that the combination
// makes sense, and then only calls the kernel (granular_kernel.h) per contact. Parameter names,
// units and defaults: plugins/granular/README.md and each model's README.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "plugins/granular/granular_kernel.h"
#include "seedbed/contact/model.h"

namespace seedbed::contact {

// A registered model name and the sub-models it uses unless params choose others.
struct GranularPreset {
  std::string_view name;
  kernel::NormalLaw normal;
  kernel::DampingLaw damping;
  kernel::TangentialLaw tangential;
  kernel::RollingLaw rolling;  // used when rolling_friction > 0
};

class GranularModel final : public ContactModel {
 public:
  GranularModel(std::string name, const kernel::GranularParams<double>& params);

  std::string_view Name() const override { return name_; }
  std::span<const HistorySlot> HistorySlots() const override { return slots_; }
  void Evaluate(std::span<const ContactState> contacts,
                std::span<ContactResult> results) const override;
  double ContactDuration(double r_eff, double m_eff, double speed) const override;
  bool ReportsTorques() const override { return false; }
  std::span<const std::string_view> BranchNames() const override;
  double StoredEnergy(std::span<const ContactState> contacts) const override;

  // The resolved parameters (for tests, diagnostics and evaluating the kernel on other scalars).
  const kernel::GranularParams<double>& Params() const { return params_; }

 private:
  template <kernel::NormalLaw N>
  void EvaluateAs(std::span<const ContactState> contacts, std::span<ContactResult> results) const;

  std::string name_;
  kernel::GranularParams<double> params_;
  std::vector<HistorySlot> slots_;
};

// Creates the model of one material pair. Reads from context.params the slot choices (normal,
// damping, tangential, rolling) with `preset`'s defaults and each chosen sub-model's parameters;
// throws Error naming the parameter for a bad value or an incompatible combination, and naming the
// material for bad material data.
std::unique_ptr<ContactModel> MakeGranularModel(const GranularPreset& preset,
                                                const PairContext& context);

}  // namespace seedbed::contact
