#include "plugins/granular/granular_model.h"

#include <cmath>

#include "plugins/eepa/eepa_model.h"
#include "plugins/linear/linear_model.h"
#include "seedbed/contact/param_checks.h"

namespace seedbed::contact {

namespace {

using kernel::DampingLaw;
using kernel::NormalLaw;
using kernel::RollingLaw;
using kernel::TangentialLaw;

constexpr std::string_view kNormalNames[] = {"hertz", "linear", "eepa"};
constexpr std::string_view kDampingNames[] = {"none", "edem", "linear"};
constexpr std::string_view kTangentialNames[] = {"none", "mindlin", "linear", "eepa"};
constexpr std::string_view kRollingNames[] = {"none", "constant_torque"};

template <class Enum, std::size_t N>
std::string_view NameOf(const std::string_view (&names)[N], Enum e) {
  return names[static_cast<std::size_t>(e)];
}

constexpr std::string_view kEepaBranches[] = {"loading", "unloading", "adhesive"};

constexpr HistorySlot kEepaSlots[] = {{"eepa.delta_max", 1, SwapRule::kKeep},
                                      {"eepa.delta_p_pow_n", 1, SwapRule::kKeep},
                                      {"eepa.adhesion_stiffness", 1, SwapRule::kKeep}};
constexpr HistorySlot kSpringSlot{"tangential.spring", 3, SwapRule::kNegate};

void CheckMaterial(std::string_view model, const PairContext& c, const Material& m) {
  const auto where = [&] {
    return StrCat("contact model '", model, "' for materials (", c.a.name, ", ", c.b.name,
                  "): material '", m.name, "': ");
  };
  if (!(m.youngs_modulus > 0) || !std::isfinite(m.youngs_modulus)) {
    Fail(where(), "youngs_modulus = ", m.youngs_modulus, ": must be > 0");
  }
  if (!(m.poisson_ratio > -1 && m.poisson_ratio <= 0.5)) {
    Fail(where(), "poisson_ratio = ", m.poisson_ratio, ": must be in (-1, 0.5]");
  }
}

void CheckCoefficients(std::string_view model, const PairContext& c) {
  const auto fail = [&](std::string_view what, double v, std::string_view bound) {
    Fail("contact model '", model, "' for materials (", c.a.name, ", ", c.b.name, "): ", what,
         " = ", v, ": ", bound);
  };
  const PairCoefficients& k = c.coefficients;
  if (!(k.restitution > 0 && k.restitution <= 1)) {
    fail("restitution", k.restitution, "must be in (0, 1]");
  }
  if (!(k.friction >= 0) || !std::isfinite(k.friction))
    fail("friction", k.friction, "must be >= 0");
  if (!(k.rolling_friction >= 0) || !std::isfinite(k.rolling_friction)) {
    fail("rolling_friction", k.rolling_friction, "must be >= 0");
  }
}

}  // namespace

GranularModel::GranularModel(std::string name, const kernel::GranularParams<double>& params)
    : name_(std::move(name)), params_(params) {
  if (params_.normal == NormalLaw::kEepa)
    slots_.assign(std::begin(kEepaSlots), std::end(kEepaSlots));
  if (params_.tangential != TangentialLaw::kNone) slots_.push_back(kSpringSlot);
  params_.normal_history = params_.normal == NormalLaw::kEepa ? kernel::kEepaHistorySize : 0;
  params_.history_size = HistorySize();
}

template <NormalLaw N>
void GranularModel::EvaluateAs(std::span<const ContactState> contacts,
                               std::span<ContactResult> results) const {
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const ContactState& c = contacts[i];
    const kernel::ContactOutput<double> out = kernel::EvaluateGranular<N>(params_, c, c.history);
    results[i] = {out.force, Vec3::Zero(), Vec3::Zero(), out.rolling_a, out.rolling_b, out.branch};
  }
}

void GranularModel::Evaluate(std::span<const ContactState> contacts,
                             std::span<ContactResult> results) const {
  SEEDBED_ASSERT(contacts.size() == results.size());
  switch (params_.normal) {
    case NormalLaw::kHertz:
      return EvaluateAs<NormalLaw::kHertz>(contacts, results);
    case NormalLaw::kLinear:
      return EvaluateAs<NormalLaw::kLinear>(contacts, results);
    case NormalLaw::kEepa:
      return EvaluateAs<NormalLaw::kEepa>(contacts, results);
  }
}

double GranularModel::ContactDuration(double r_eff, double m_eff, double speed) const {
  switch (params_.normal) {
    case NormalLaw::kHertz:
      return kernel::HertzContactDuration(params_.youngs_eff, r_eff, m_eff, speed);
    case NormalLaw::kLinear:
      return kernel::LinearContactDuration(params_.normal_stiffness, m_eff);
    case NormalLaw::kEepa:
      break;
  }
  return kernel::EepaImpactDuration(params_.eepa, r_eff, m_eff, speed);
}

double GranularModel::StoredEnergy(std::span<const ContactState> contacts) const {
  double sum = 0;
  for (const ContactState& c : contacts) {
    switch (params_.normal) {
      case NormalLaw::kHertz:
        sum += kernel::StoredEnergyGranular<NormalLaw::kHertz>(params_, c);
        break;
      case NormalLaw::kLinear:
        sum += kernel::StoredEnergyGranular<NormalLaw::kLinear>(params_, c);
        break;
      case NormalLaw::kEepa:
        sum += kernel::StoredEnergyGranular<NormalLaw::kEepa>(params_, c);
        break;
    }
  }
  return sum;
}

std::span<const std::string_view> GranularModel::BranchNames() const {
  if (params_.normal == NormalLaw::kEepa) return kEepaBranches;
  return {};
}

std::unique_ptr<ContactModel> MakeGranularModel(const GranularPreset& preset,
                                                const PairContext& context) {
  SEEDBED_ASSERT(context.params != nullptr);
  const ParamReader& r = *context.params;
  CheckMaterial(preset.name, context, context.a);
  CheckMaterial(preset.name, context, context.b);
  CheckCoefficients(preset.name, context);

  kernel::GranularParams<double> p;
  // Slots. The rolling slot defaults to none when there is no rolling friction.
  const RollingLaw rolling_default =
      context.coefficients.rolling_friction > 0 ? preset.rolling : RollingLaw::kNone;
  p.normal = static_cast<NormalLaw>(
      Choice(r, "normal", NameOf(kNormalNames, preset.normal), {"hertz", "linear", "eepa"}));
  p.damping = static_cast<DampingLaw>(
      Choice(r, "damping", NameOf(kDampingNames, preset.damping), {"none", "edem", "linear"}));
  p.tangential = static_cast<TangentialLaw>(Choice(r, "tangential",
                                                   NameOf(kTangentialNames, preset.tangential),
                                                   {"none", "mindlin", "linear", "eepa"}));
  p.rolling = static_cast<RollingLaw>(
      Choice(r, "rolling", NameOf(kRollingNames, rolling_default), {"none", "constant_torque"}));

  // Compatibility, checked once here rather than per contact.
  const std::string_view normal_name = NameOf(kNormalNames, p.normal);
  if (p.tangential == TangentialLaw::kEepa && p.normal != NormalLaw::kEepa) {
    r.Reject("tangential",
             StrCat("the eepa tangential stiffness xi_tm n k1 d^(n-1) needs normal: eepa (this "
                    "pair has normal: ",
                    normal_name, "); use tangential: mindlin or linear"));
  }
  if (p.damping == DampingLaw::kEdem && p.normal == NormalLaw::kLinear) {
    r.Reject("damping",
             "the edem damping uses the Hertzian stiffness 2 E* sqrt(R* d) and does not fit "
             "normal: linear; use damping: linear");
  }
  if (p.damping == DampingLaw::kLinear && p.normal != NormalLaw::kLinear) {
    r.Reject("damping", StrCat("the linear damping is exact only for normal: linear (this pair "
                               "has normal: ",
                               normal_name, "); use damping: edem"));
  }

  // Material-pair constants.
  p.youngs_eff = EffectiveYoungs(context.a, context.b);
  p.shear_eff = EffectiveShear(context.a, context.b);
  p.edem_tangential_ratio = std::sqrt(4 * p.shear_eff / p.youngs_eff);
  p.friction = context.coefficients.friction;
  p.rolling_friction = context.coefficients.rolling_friction;
  p.beta = DampingBeta(context.coefficients.restitution);

  // Sub-model parameters, only those of the chosen laws (anything else is an unknown key).
  if (p.normal == NormalLaw::kLinear) p.normal_stiffness = ReadLinearNormalStiffness(r);
  if (p.normal == NormalLaw::kEepa) p.eepa = ReadEepaNormalParams(r, p.youngs_eff);
  if (p.damping == DampingLaw::kNone) p.beta = 0;
  if (p.tangential == TangentialLaw::kLinear) {
    p.tangential_stiffness = ReadLinearTangentialStiffness(r, p.normal_stiffness);
  }
  if (p.tangential == TangentialLaw::kEepa) {
    p.tangential_stiffness_multiplier = ReadEepaTangentialMultiplier(r);
  }
  return std::make_unique<GranularModel>(std::string(preset.name), p);
}

}  // namespace seedbed::contact
