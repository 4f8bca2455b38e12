// The statistical layer over the fuzzy output (paper section 2.4, SPEC section 5): it turns the
// stream of fuzzy labels into occasional timed piston moves, so that a short force spike does
// not move the roller. Pure: labels in, drive commands out.
//
// - Weights: label H in {PB, PM, PS, ZO, NS, NM, NB} -> C in {c3, c2, c1, 0, -c1, -c2, -c3} with
//   c1 = f1 * dT, c2 = f2 * dT, c3 = f3 * dT seconds (paper: f = 1/4, 1/2, 1).
// - C0 = (sum of the last M weights) / M, M = dT / dt samples (eq. 13), updated every sample (the
//   rolling model: each new weight replaces the oldest). The window starts filled with zeros
//   (ZO), so C0 is defined from the first sample; with the default rule the first decision
//   falls when the window holds exactly the first period's weights.
// - Piston rules (the decision is a signed drive time in seconds at full rod speed, + = deeper):
//   * period_end (default, SPEC section 5): at the end of every period dT (every M-th sample),
//     if |C0| > dead_band_s, drive gain * |C0| seconds in the direction of sign(C0).
//   * rolling_threshold: at any sample, if |C0| > dead_band_s and no move was commanded in the
//     last hold_off_s seconds, drive gain * |C0| seconds in the direction of sign(C0).
//   The drive time is capped at max_drive_s.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "experiments/control/fuzzy_inference.h"

namespace seedbed {
class Config;
}
namespace seedbed::io {
class Group;
}

namespace seedbed::experiments {

struct StatisticsOptions {
  enum class Rule { kPeriodEnd, kRollingThreshold };
  double sample_period_s = 0.025;  // dt [s]: the controller's sample period (40 Hz on the machine)
  double period_s = 2.0;           // dT [s]: the statistical period (2 s on the machine)
  // c1, c2, c3 as fractions of dT (paper: 1/4, 1/2, 1); 0 < f1 < f2 < f3.
  std::array<double, 3> weight_fractions = {0.25, 0.5, 1.0};
  Rule rule = Rule::kPeriodEnd;
  // |C0| must exceed this [s] to move; negative means the default c1 / 2.
  double dead_band_s = -1;
  double drive_gain = 1.0;  // drive time = gain * |C0| [-], > 0
  double max_drive_s = -1;  // cap on one drive [s]; negative means dT
  double hold_off_s = -1;   // rolling_threshold only: minimum time between moves [s]; < 0: dT

  // Reads `node` (the `statistics:` mapping); `sample_period_s` comes from the controller.
  static StatisticsOptions FromConfig(const Config& node, double sample_period_s);
  // Throws seedbed::Error naming the offending option: dT not a whole multiple of dt, weights not
  // increasing, non-positive gain...
  void Validate() const;

  int SamplesPerPeriod() const;  // M
  double Weight(Label l) const;  // C for a label [s]
  double DeadBand_s() const {
    return dead_band_s < 0 ? 0.5 * weight_fractions[0] * period_s : dead_band_s;
  }
  double MaxDrive_s() const { return max_drive_s < 0 ? period_s : max_drive_s; }
  double HoldOff_s() const { return hold_off_s < 0 ? period_s : hold_off_s; }
};

std::string RuleName(StatisticsOptions::Rule rule);

class StatisticalLayer {
 public:
  explicit StatisticalLayer(const StatisticsOptions& options);

  struct Step {
    double weight_s = 0;            // C of this sample
    double c0_s = 0;                // C0 after this sample
    std::optional<double> drive_s;  // a move decided at this sample (signed seconds, + deeper)
  };
  // One sample's label.
  Step Push(Label label);
  void Reset();
  // Checkpoints: the weight window, its position, the sample count (the phase within dT) and
  // the last move. Restore throws seedbed::Error if the window length differs (another M).
  void Save(io::Group& group) const;
  void Restore(const io::Group& group);

  double C0() const { return c0_; }
  const StatisticsOptions& Options() const { return options_; }

 private:
  StatisticsOptions options_;
  int m_;
  std::vector<double> window_;  // ring buffer of the last M weights
  std::size_t next_ = 0;        // slot the next weight goes to
  std::int64_t samples_ = 0;    // samples pushed since Reset
  std::int64_t last_move_ = 0;  // sample index of the last move (rolling_threshold)
  bool moved_ = false;
  double c0_ = 0;
};

}  // namespace seedbed::experiments
