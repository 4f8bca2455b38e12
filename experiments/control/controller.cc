#include "experiments/control/controller.h"

#include "experiments/control/fuzzy_controller.h"
#include "experiments/control/pid_controller.h"
#include "seedbed/core/config.h"
#include "seedbed/io/h5.h"

namespace seedbed::experiments {

ConstantPositionController::ConstantPositionController(double sample_period_s)
    : dt_(sample_period_s) {
  if (!(dt_ > 0)) Fail("constant controller: sample_period_s must be > 0");
}

ControlOutput ConstantPositionController::Update(const ControlInput& input) {
  ControlOutput out;
  out.e_N = input.force_N - input.setpoint_N;
  out.ec_N = have_previous_ ? out.e_N - previous_e_ : 0.0;
  previous_e_ = out.e_N;
  have_previous_ = true;
  return out;
}

void CheckControllerState(const io::Group& group, const std::string& name) {
  const auto stored = group.Attribute<std::string>("controller");
  if (stored != name) {
    Fail(group.FileName(), ": ", group.Path(), ": state of a '", stored,
         "' controller, the config has '", name, "'");
  }
}

void ConstantPositionController::Save(io::Group& group) const {
  group.SetAttribute("controller", Name());
  group.SetAttribute("previous_e_N", previous_e_);
  group.SetAttribute("have_previous", static_cast<std::int64_t>(have_previous_));
}

void ConstantPositionController::Restore(const io::Group& group) {
  CheckControllerState(group, Name());
  previous_e_ = group.Attribute<double>("previous_e_N");
  have_previous_ = group.Attribute<std::int64_t>("have_previous") != 0;
}

std::unique_ptr<Controller> MakeController(const Config& node) {
  const std::string type = node.OneOf("type", "fuzzy", {"fuzzy", "pid", "constant"});
  // 40 Hz: the machine's sampling rate (paper section 3.2).
  const double dt = node.Positive("sample_period_s", 0.025);
  // Both option sets are validated when present, so switching `type` never hides a typo.
  std::unique_ptr<Controller> fuzzy, pid;
  if (type == "fuzzy" || node.Has("fuzzy")) {
    fuzzy =
        std::make_unique<FuzzyController>(FuzzyOptions::FromConfig(node.ChildOrEmpty("fuzzy"), dt));
  }
  if (type == "pid" || node.Has("pid")) {
    pid = std::make_unique<PidController>(PidOptions::FromConfig(node.ChildOrEmpty("pid"), dt));
  }
  if (type == "fuzzy") return fuzzy;
  if (type == "pid") return pid;
  return std::make_unique<ConstantPositionController>(dt);
}

}  // namespace seedbed::experiments
