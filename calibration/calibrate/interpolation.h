// Monotone interpolation for force set points: the depth at which a DEM run's Fn0(h) equals a
// set point, from passes at a few depths, and SC at that depth.
#pragma once

#include <vector>

namespace seedbed::calibration {

// Piecewise-cubic Hermite interpolation with Fritsch-Carlson slopes: through every point, monotone
// wherever the data are, no overshoot. Beyond the ends it continues linearly with the slope of
// the end segment. x strictly increasing, at least two points (Error otherwise).
class Pchip {
 public:
  Pchip(std::vector<double> x, std::vector<double> y);
  double operator()(double x) const;

 private:
  std::vector<double> x_, y_, d_;
};

// The non-decreasing sequence closest to y in least squares (pool adjacent violators).
std::vector<double> IsotonicIncreasing(const std::vector<double>& y);

struct SetpointDepth {
  double depth_mm = 0;
  bool extrapolated = false;  // beyond the deepest pass
};

// The depth at which Fn0 reaches `force_N`: Fn0 at `depths_mm` (increasing, > 0) made
// non-decreasing, anchored at Fn0(0) = 0 (the roller just touches the surface), interpolated
// with Pchip and solved by bisection. Beyond the deepest pass the last segment's slope is
// extended. Error if Fn0 does not grow with depth at all.
SetpointDepth DepthForForce(const std::vector<double>& depths_mm, const std::vector<double>& fn0_N,
                            double force_N);

}  // namespace seedbed::calibration
