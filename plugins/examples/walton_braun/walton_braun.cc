// An out-of-tree contact-model plugin: the Walton-Braun (1986) linear hysteretic normal force,
//   loading   f = k1 d                      while d >= d_max (d_max <- d)
//   unloading f = k2 (d - d0), d0 = d_max (1 - k1/k2), and f = 0 below d0 (no tension),
// with one history double (d_max). It uses only the header-only plugin API (seedbed/contact/
// model.h, param_checks.h) and builds against the installed package; plugins/README.md walks
// through it.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "seedbed/contact/model.h"
#include "seedbed/contact/param_checks.h"

namespace walton_braun {

using seedbed::contact::ContactModel;
using seedbed::contact::ContactResult;
using seedbed::contact::ContactState;
using seedbed::contact::HistorySlot;

// The pure kernel: force [N] on b along n at overlap d > 0; updates d_max.
template <class T>
T NormalForce(T k1, T k2, T d, T& d_max, int& branch) {
  if (d >= d_max) {
    d_max = d;
    branch = 0;
    return k1 * d;
  }
  branch = 1;
  const T d0 = d_max * (T(1) - k1 / k2);
  return d > d0 ? k2 * (d - d0) : T(0);
}

class WaltonBraun final : public ContactModel {
 public:
  WaltonBraun(double k1, double k2) : k1_(k1), k2_(k2) {}

  std::string_view Name() const override { return "walton_braun"; }
  std::span<const HistorySlot> HistorySlots() const override { return kSlots; }
  std::span<const std::string_view> BranchNames() const override { return kBranches; }

  void Evaluate(std::span<const ContactState> contacts,
                std::span<ContactResult> results) const override {
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const ContactState& c = contacts[i];
      ContactResult& r = results[i];
      r.force = NormalForce(k1_, k2_, c.overlap, c.history[0], r.branch) * c.normal;
      r.torque_a.setZero();
      r.torque_b.setZero();
      r.rolling_a = 0;
      r.rolling_b = 0;
    }
  }

  // Loading quarter period at k1 plus unloading quarter period at k2.
  double ContactDuration(double, double m_eff, double) const override {
    return 0.5 * seedbed::kPi * (std::sqrt(m_eff / k1_) + std::sqrt(m_eff / k2_));
  }

 private:
  static constexpr HistorySlot kSlots[] = {
      {"walton_braun.delta_max", 1, seedbed::contact::SwapRule::kKeep}};
  static constexpr std::string_view kBranches[] = {"loading", "unloading"};
  double k1_, k2_;
};

std::unique_ptr<ContactModel> Make(const seedbed::contact::PairContext& context) {
  using namespace seedbed::contact;
  const ParamReader& p = *context.params;
  const double k1 = RequireNumberIn(p, "loading_stiffness", Above(0), kNoUpperBound);
  const double k2 = NumberIn(p, "unloading_stiffness", 2 * k1, AtLeast(k1), kNoUpperBound);
  return std::make_unique<WaltonBraun>(k1, k2);
}

void Register(seedbed::contact::ModelRegistrar& registrar) {
  registrar.Add("walton_braun", "Walton-Braun linear hysteretic normal force (example plugin)",
                &Make);
}

}  // namespace walton_braun

SEEDBED_CONTACT_PLUGIN(walton_braun::Register)
