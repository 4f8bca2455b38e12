// A PID baseline behind the same controller interface. The output is a rod duty u in [-1, 1]
// (fraction of full rod speed, + = deeper) held for one sample: drive_s = u * dt every sample.
//
//   e = F - F0;  u = -(kp * e + ki * I + kd * D), clamped to [-1, 1];
//   I = integral of e dt, frozen while u is saturated in the direction that would grow it
//       (conditional anti-windup);
//   D = de/dt through a first-order filter with time constant derivative_filter_s.
// Inside |e| <= dead_band_N the rod is held (u = 0, I keeps integrating).
#pragma once

#include "experiments/control/controller.h"

namespace seedbed::experiments {

struct PidOptions {
  double sample_period_s = 0.025;    // dt [s]
  double kp_per_N = 1.0 / 1000.0;    // duty per N of error
  double ki_per_Ns = 1.0 / 4000.0;   // duty per N s
  double kd_s_per_N = 0.0;           // duty per N/s
  double derivative_filter_s = 0.2;  // [s], >= 0 (0: raw difference)
  double dead_band_N = 0.0;          // [N], >= 0

  static PidOptions FromConfig(const Config& node, double sample_period_s);
};

class PidController final : public Controller {
 public:
  explicit PidController(const PidOptions& options);
  std::string Name() const override { return "pid"; }
  double SamplePeriod_s() const override { return options_.sample_period_s; }
  ControlOutput Update(const ControlInput& input) override;
  void Reset() override;
  void Save(io::Group& group) const override;
  void Restore(const io::Group& group) override;

 private:
  PidOptions options_;
  double integral_ = 0;
  double derivative_ = 0;
  double previous_e_ = 0;
  bool have_previous_ = false;
};

}  // namespace seedbed::experiments
