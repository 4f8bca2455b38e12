// Seeded random processes along the track, of unit amplitude: the surrogate plant scales them by
// the configured amplitudes, so that a fit of the amplitudes sees the same random numbers at
// every evaluation (common random numbers) and its objective is smooth and deterministic.
#pragma once

#include <vector>

#include "seedbed/core/rng.h"

namespace seedbed::experiments {

// A stationary Gauss-Markov (Ornstein-Uhlenbeck) profile w(x) with zero mean, unit variance and
// autocorrelation exp(-|dx| / correlation_m), sampled exactly on a grid of spacing grid_m over
// [0, length_m] and interpolated linearly in between (x is clamped to the grid).
class GaussMarkovProfile {
 public:
  GaussMarkovProfile() = default;
  GaussMarkovProfile(Rng rng, double length_m, double correlation_m, double grid_m);
  double operator()(double x_m) const;

 private:
  double grid_m_ = 1;
  std::vector<double> values_{0.0, 0.0};
};

// A piecewise-constant profile: levels drawn from N(0, 1) that change at positions separated by
// gaps of transition_m plus an exponentially distributed part of mean mean_spacing_m, each change
// a linear ramp over transition_m. Models slope changes of the field: a step in the roller's depth
// offset.
class StepProfile {
 public:
  StepProfile() = default;
  StepProfile(Rng rng, double length_m, double mean_spacing_m, double transition_m);
  double operator()(double x_m) const;
  // Positions where a change starts (for tests and plots).
  const std::vector<double>& ChangePositions() const { return starts_; }

 private:
  double transition_m_ = 0;
  std::vector<double> starts_;       // change k starts at starts_[k] and ends transition_m_ later
  std::vector<double> levels_{0.0};  // levels_[k] holds before change k, levels_[k+1] after it
};

}  // namespace seedbed::experiments
