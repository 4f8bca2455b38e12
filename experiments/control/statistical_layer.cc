#include "experiments/control/statistical_layer.h"

#include <cmath>
#include <numeric>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"
#include "seedbed/io/h5.h"

namespace seedbed::experiments {

std::string RuleName(StatisticsOptions::Rule rule) {
  return rule == StatisticsOptions::Rule::kPeriodEnd ? "period_end" : "rolling_threshold";
}

StatisticsOptions StatisticsOptions::FromConfig(const Config& node, double sample_period_s) {
  StatisticsOptions o;
  o.sample_period_s = sample_period_s;
  o.period_s = node.Positive("period_s", o.period_s);
  auto f = node.Get<std::vector<double>>(
      "weight_fractions", {o.weight_fractions[0], o.weight_fractions[1], o.weight_fractions[2]});
  if (f.size() != 3) {
    Fail(node.Origin(), ": ", node.KeyPath("weight_fractions"), ": need three fractions of dT ",
         "for c1, c2, c3 (paper: [0.25, 0.5, 1.0]), got ", f.size());
  }
  o.weight_fractions = {f[0], f[1], f[2]};
  std::string rule = node.OneOf("rule", RuleName(o.rule), {"period_end", "rolling_threshold"});
  o.rule = rule == "period_end" ? Rule::kPeriodEnd : Rule::kRollingThreshold;
  // Defaults derived from dT are written out resolved, so the stored config shows the values used.
  o.dead_band_s = node.NonNegative("dead_band_s", 0.5 * o.weight_fractions[0] * o.period_s);
  o.drive_gain = node.Positive("drive_gain", o.drive_gain);
  o.max_drive_s = node.Positive("max_drive_s", o.period_s);
  if (o.rule == Rule::kRollingThreshold) {
    o.hold_off_s = node.NonNegative("hold_off_s", o.period_s);
  }
  try {
    o.Validate();
  } catch (const Error& e) {
    Fail(node.Origin(), ": ", node.Path(), ": ", e.what());
  }
  return o;
}

void StatisticsOptions::Validate() const {
  if (!(sample_period_s > 0) || !std::isfinite(sample_period_s)) {
    Fail("sample_period_s = ", sample_period_s, ": must be > 0");
  }
  if (!(period_s > 0) || !std::isfinite(period_s)) Fail("period_s = ", period_s, ": must be > 0");
  const double ratio = period_s / sample_period_s;
  const double m = std::round(ratio);
  if (m < 1 || std::abs(ratio - m) > 1e-9 * ratio) {
    Fail("period_s = ", period_s, " s is not a whole multiple of the sample period ",
         sample_period_s, " s (M = dT/dt = ", ratio, " must be an integer >= 1)");
  }
  if (!(weight_fractions[0] > 0 && weight_fractions[0] < weight_fractions[1] &&
        weight_fractions[1] < weight_fractions[2])) {
    Fail("weight_fractions = [", weight_fractions[0], ", ", weight_fractions[1], ", ",
         weight_fractions[2], "]: need 0 < f1 < f2 < f3");
  }
  if (!(drive_gain > 0)) Fail("drive_gain = ", drive_gain, ": must be > 0");
  if (!(DeadBand_s() >= 0)) Fail("dead_band_s = ", dead_band_s, ": must be >= 0");
  if (!(MaxDrive_s() > 0)) Fail("max_drive_s = ", max_drive_s, ": must be > 0");
}

int StatisticsOptions::SamplesPerPeriod() const {
  return static_cast<int>(std::round(period_s / sample_period_s));
}

double StatisticsOptions::Weight(Label l) const {
  const int k = static_cast<int>(l);
  if (k == 0) return 0.0;
  const double c = weight_fractions[static_cast<std::size_t>(std::abs(k) - 1)] * period_s;
  return k > 0 ? c : -c;
}

StatisticalLayer::StatisticalLayer(const StatisticsOptions& options) : options_(options) {
  options_.Validate();
  m_ = options_.SamplesPerPeriod();
  Reset();
}

void StatisticalLayer::Reset() {
  window_.assign(static_cast<std::size_t>(m_), 0.0);
  next_ = 0;
  samples_ = 0;
  last_move_ = 0;
  moved_ = false;
  c0_ = 0;
}

void StatisticalLayer::Save(io::Group& group) const {
  group.WriteVector("window_s", window_);
  group.SetAttribute("next", static_cast<std::int64_t>(next_));
  group.SetAttribute("samples", samples_);
  group.SetAttribute("last_move", last_move_);
  group.SetAttribute("moved", static_cast<std::int64_t>(moved_));
  group.SetAttribute("c0_s", c0_);
}

void StatisticalLayer::Restore(const io::Group& group) {
  std::vector<double> window = group.ReadVector<double>("window_s");
  if (window.size() != window_.size()) {
    Fail(group.FileName(), ": ", group.Path(), ": C0 window of ", window.size(),
         " samples, the config gives M = ", window_.size());
  }
  const auto next = group.Attribute<std::int64_t>("next");
  if (next < 0 || next >= static_cast<std::int64_t>(window.size())) {
    Fail(group.FileName(), ": ", group.Path(), ": window position ", next, " out of range");
  }
  window_ = std::move(window);
  next_ = static_cast<std::size_t>(next);
  samples_ = group.Attribute<std::int64_t>("samples");
  last_move_ = group.Attribute<std::int64_t>("last_move");
  moved_ = group.Attribute<std::int64_t>("moved") != 0;
  c0_ = group.Attribute<double>("c0_s");
}

StatisticalLayer::Step StatisticalLayer::Push(Label label) {
  Step step;
  step.weight_s = options_.Weight(label);
  window_[next_] = step.weight_s;
  next_ = (next_ + 1) % window_.size();
  ++samples_;
  // Summed afresh each sample (M is small), so C0 carries no round-off drift over a long run.
  c0_ = std::accumulate(window_.begin(), window_.end(), 0.0) / m_;
  step.c0_s = c0_;

  bool decide = false;
  if (options_.rule == StatisticsOptions::Rule::kPeriodEnd) {
    decide = samples_ % m_ == 0;
  } else {
    const double since = static_cast<double>(samples_ - last_move_) * options_.sample_period_s;
    decide = !moved_ || since >= options_.HoldOff_s() - 1e-9 * options_.sample_period_s;
  }
  if (decide && std::abs(c0_) > options_.DeadBand_s()) {
    const double t = std::min(options_.drive_gain * std::abs(c0_), options_.MaxDrive_s());
    step.drive_s = c0_ > 0 ? t : -t;
    last_move_ = samples_;
    moved_ = true;
  }
  return step;
}

}  // namespace seedbed::experiments
