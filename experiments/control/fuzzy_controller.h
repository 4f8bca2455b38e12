// The paper's compact-force controller: fuzzy inference on (e, ec) followed by the statistical
// layer (paper sections 2.3-2.4, SPEC section 5). Pure: samples in, commands out.
//
// Per sample, in this order:
//   e = F - F0;  ec = e - e_previous (0 on the first sample);
//   e_N = ke * e, ec_N = kec * ec (the scaling factors; inputs beyond [-3, 3] saturate);
//   (h, label) = FuzzyInference(rules).Evaluate(e_N, ec_N);
//   C = weight(label); C0 = rolling mean over M = dT/dt samples; the piston rule may emit a drive.
#pragma once

#include "experiments/control/controller.h"
#include "experiments/control/fuzzy_inference.h"
#include "experiments/control/statistical_layer.h"

namespace seedbed::experiments {

struct FuzzyOptions {
  double sample_period_s = 0.025;  // dt [s]
  // Scaling factors onto the normalised universe [-3, 3]: e_N = ke * e, ec_N = kec * ec [1/N].
  // Defaults: PB at |e| = 375 N, so that the ZO zone (|e| < 156 N at ec = 0) lies well inside the
  // paper's +-300 N band and an error beyond the band gives at least NM/PM; PB at |ec| = 600 N per
  // sample, about four times the spread of ec from 100 N of sensor noise at 40 Hz.
  double ke_per_N = 0.008;
  double kec_per_N = 0.005;
  RuleTable rules = PaperRuleTable();
  StatisticsOptions statistics;

  // Reads the `fuzzy:` mapping (keys ke_per_N, kec_per_N, rules, statistics).
  static FuzzyOptions FromConfig(const Config& node, double sample_period_s);
};

class FuzzyController final : public Controller {
 public:
  explicit FuzzyController(const FuzzyOptions& options);
  std::string Name() const override { return "fuzzy"; }
  double SamplePeriod_s() const override { return options_.sample_period_s; }
  ControlOutput Update(const ControlInput& input) override;
  void Reset() override;
  void Save(io::Group& group) const override;
  void Restore(const io::Group& group) override;

  const FuzzyOptions& Options() const { return options_; }
  const FuzzyInference& Inference() const { return inference_; }

 private:
  FuzzyOptions options_;
  FuzzyInference inference_;
  StatisticalLayer statistics_;
  double previous_e_ = 0;
  bool have_previous_ = false;
};

}  // namespace seedbed::experiments
