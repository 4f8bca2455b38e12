// The distribution of clump scale factors: every clump is its template scaled by a factor s
// drawn from it (lengths x s, so at s = 1 the primary sphere is 10 mm across). Read from config:
//
//   scale: {distribution: uniform, min: 0.6, max: 1.5}          # default (SPEC section 2)
//   scale: {distribution: fixed, value: 1.0}
//   scale: {distribution: normal, mean: 1.0, sd: 0.2, min: 0.6, max: 1.5}   # truncated
//
// Keys: uniform -> min (0.6), max (1.5); fixed -> value (1.0); normal -> mean ((min+max)/2),
// sd ((max-min)/4), min (0.6), max (1.5). All must be finite and > 0, min <= max (min < max for
// normal). Samples come from seedbed::Rng, so a seed gives the same sizes on every platform
// whose libm gives the same erfc/exp (uniform and fixed need no libm at all).
#pragma once

#include <string>

#include "seedbed/core/config.h"
#include "seedbed/core/rng.h"

namespace seedbed::particles {

class SizeDistribution {
 public:
  enum class Kind { kUniform, kFixed, kNormal };

  // Reads the keys above from `node` (a mapping); Error naming the key and the bound broken.
  static SizeDistribution FromConfig(const Config& node);
  static SizeDistribution Uniform(double min, double max);
  static SizeDistribution Fixed(double value);
  // Normal(mean, sd) truncated to [min, max].
  static SizeDistribution Normal(double mean, double sd, double min, double max);

  Kind kind() const { return kind_; }
  double Min() const { return min_; }
  double Max() const { return max_; }
  // One scale factor, in [Min(), Max()].
  double Sample(Rng& rng) const;
  // E[s] and E[s^3] (the mean volume factor, for estimating how many clumps fill a volume).
  double Mean() const;
  double MeanCube() const;
  // "uniform [0.6, 1.5]" etc., for logs and output attributes.
  std::string Describe() const;

 private:
  SizeDistribution(Kind kind, double min, double max, double mean, double sd);
  double Moment(int power) const;

  Kind kind_;
  double min_;
  double max_;
  double mean_;
  double sd_;
};

}  // namespace seedbed::particles
