#include "experiments/plants/random_fields.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/error.h"

namespace seedbed::experiments {

GaussMarkovProfile::GaussMarkovProfile(Rng rng, double length_m, double correlation_m,
                                       double grid_m)
    : grid_m_(grid_m) {
  SEEDBED_ASSERT(length_m >= 0 && correlation_m > 0 && grid_m > 0);
  const auto n = static_cast<std::size_t>(std::ceil(length_m / grid_m)) + 2;
  const double a = std::exp(-grid_m / correlation_m);
  const double b = std::sqrt(1 - a * a);
  values_.resize(n);
  values_[0] = rng.Normal();
  for (std::size_t i = 1; i < n; ++i) values_[i] = a * values_[i - 1] + b * rng.Normal();
}

double GaussMarkovProfile::operator()(double x_m) const {
  const double u = std::clamp(x_m / grid_m_, 0.0, static_cast<double>(values_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), values_.size() - 2);
  const double f = u - static_cast<double>(i);
  return (1 - f) * values_[i] + f * values_[i + 1];
}

StepProfile::StepProfile(Rng rng, double length_m, double mean_spacing_m, double transition_m)
    : transition_m_(transition_m) {
  SEEDBED_ASSERT(length_m >= 0 && mean_spacing_m > 0 && transition_m >= 0);
  levels_.assign(1, rng.Normal());
  double x = 0;
  while (true) {
    // Gaps of transition_m plus an exponential part, so that ramps never overlap.
    x += transition_m - mean_spacing_m * std::log(1 - rng.Uniform());
    if (x > length_m) break;
    starts_.push_back(x);
    levels_.push_back(rng.Normal());
  }
}

double StepProfile::operator()(double x_m) const {
  // The last change starting at or before x.
  auto it = std::upper_bound(starts_.begin(), starts_.end(), x_m);
  const auto k = static_cast<std::size_t>(it - starts_.begin());
  if (k == 0) return levels_[0];
  const double into = x_m - starts_[k - 1];
  if (transition_m_ > 0 && into < transition_m_) {
    const double f = into / transition_m_;
    return (1 - f) * levels_[k - 1] + f * levels_[k];
  }
  return levels_[k];
}

}  // namespace seedbed::experiments
