#include "experiments/control/pid_controller.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/config.h"
#include "seedbed/io/h5.h"

namespace seedbed::experiments {

PidOptions PidOptions::FromConfig(const Config& node, double sample_period_s) {
  PidOptions o;
  o.sample_period_s = sample_period_s;
  o.kp_per_N = node.NonNegative("kp_per_N", o.kp_per_N);
  o.ki_per_Ns = node.NonNegative("ki_per_Ns", o.ki_per_Ns);
  o.kd_s_per_N = node.NonNegative("kd_s_per_N", o.kd_s_per_N);
  if (o.kp_per_N == 0 && o.ki_per_Ns == 0 && o.kd_s_per_N == 0) {
    Fail(node.Origin(), ": ", node.Path(), ": kp_per_N, ki_per_Ns and kd_s_per_N are all 0");
  }
  o.derivative_filter_s = node.NonNegative("derivative_filter_s", o.derivative_filter_s);
  o.dead_band_N = node.NonNegative("dead_band_N", o.dead_band_N);
  return o;
}

PidController::PidController(const PidOptions& options) : options_(options) {
  if (!(options_.sample_period_s > 0)) Fail("pid: sample_period_s must be > 0");
}

void PidController::Reset() {
  integral_ = 0;
  derivative_ = 0;
  previous_e_ = 0;
  have_previous_ = false;
}

ControlOutput PidController::Update(const ControlInput& input) {
  const double dt = options_.sample_period_s;
  ControlOutput out;
  out.e_N = input.force_N - input.setpoint_N;
  out.ec_N = have_previous_ ? out.e_N - previous_e_ : 0.0;
  previous_e_ = out.e_N;
  have_previous_ = true;

  const double raw_derivative = out.ec_N / dt;
  const double alpha =
      options_.derivative_filter_s > 0 ? 1.0 - std::exp(-dt / options_.derivative_filter_s) : 1.0;
  derivative_ += alpha * (raw_derivative - derivative_);

  const double candidate_integral = integral_ + out.e_N * dt;
  double u = -(options_.kp_per_N * out.e_N + options_.ki_per_Ns * candidate_integral +
               options_.kd_s_per_N * derivative_);
  // Conditional integration: keep the new integral unless it drives u further into saturation.
  const bool saturated = std::abs(u) > 1.0;
  const bool growing = (u > 0) == (-out.e_N > 0);
  if (!(saturated && growing)) integral_ = candidate_integral;
  u = std::clamp(u, -1.0, 1.0);
  if (std::abs(out.e_N) <= options_.dead_band_N) u = 0;
  out.output = u;
  out.drive_s = u * dt;
  return out;
}

void PidController::Save(io::Group& group) const {
  group.SetAttribute("controller", Name());
  group.SetAttribute("integral", integral_);
  group.SetAttribute("derivative", derivative_);
  group.SetAttribute("previous_e_N", previous_e_);
  group.SetAttribute("have_previous", static_cast<std::int64_t>(have_previous_));
}

void PidController::Restore(const io::Group& group) {
  CheckControllerState(group, Name());
  integral_ = group.Attribute<double>("integral");
  derivative_ = group.Attribute<double>("derivative");
  previous_e_ = group.Attribute<double>("previous_e_N");
  have_previous_ = group.Attribute<std::int64_t>("have_previous") != 0;
}

}  // namespace seedbed::experiments
