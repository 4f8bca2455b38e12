#include "experiments/control/fuzzy_controller.h"

#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/io/h5.h"

namespace seedbed::experiments {

FuzzyOptions FuzzyOptions::FromConfig(const Config& node, double sample_period_s) {
  FuzzyOptions o;
  o.sample_period_s = sample_period_s;
  o.ke_per_N = node.Positive("ke_per_N", o.ke_per_N);
  o.kec_per_N = node.Positive("kec_per_N", o.kec_per_N);
  if (!node.Has("rules")) {
    const auto rows = FormatRuleTable(PaperRuleTable());
    node.Get<std::vector<std::string>>("rules", {rows.begin(), rows.end()});
  }
  Config rules = node.List("rules");
  o.rules = ParseRuleTable(rules);
  o.statistics = StatisticsOptions::FromConfig(node.ChildOrEmpty("statistics"), sample_period_s);
  return o;
}

FuzzyController::FuzzyController(const FuzzyOptions& options)
    : options_(options), inference_(options.rules), statistics_(options.statistics) {}

void FuzzyController::Reset() {
  statistics_.Reset();
  have_previous_ = false;
  previous_e_ = 0;
}

void FuzzyController::Save(io::Group& group) const {
  group.SetAttribute("controller", Name());
  group.SetAttribute("previous_e_N", previous_e_);
  group.SetAttribute("have_previous", static_cast<std::int64_t>(have_previous_));
  io::Group s = group.CreateGroup("statistics");
  statistics_.Save(s);
}

void FuzzyController::Restore(const io::Group& group) {
  CheckControllerState(group, Name());
  previous_e_ = group.Attribute<double>("previous_e_N");
  have_previous_ = group.Attribute<std::int64_t>("have_previous") != 0;
  statistics_.Restore(group.OpenGroup("statistics"));
}

ControlOutput FuzzyController::Update(const ControlInput& input) {
  ControlOutput out;
  out.e_N = input.force_N - input.setpoint_N;
  out.ec_N = have_previous_ ? out.e_N - previous_e_ : 0.0;
  previous_e_ = out.e_N;
  have_previous_ = true;
  out.e_norm = options_.ke_per_N * out.e_N;
  out.ec_norm = options_.kec_per_N * out.ec_N;
  const auto inference = inference_.Evaluate(out.e_norm, out.ec_norm);
  out.output = inference.value;
  out.label = static_cast<int>(inference.label);
  const auto step = statistics_.Push(inference.label);
  out.weight_s = step.weight_s;
  out.c0_s = step.c0_s;
  out.drive_s = step.drive_s;
  return out;
}

}  // namespace seedbed::experiments
