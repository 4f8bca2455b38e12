// Monotone interpolation and the depth of a force set point
// (calibration/calibrate/interpolation.h).
#include "calibration/calibrate/interpolation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seedbed/core/error.h"

namespace seedbed::calibration {
namespace {

TEST(Pchip, ThroughThePointsExactOnLinesAndMonotone) {
  const Pchip line({0, 1, 3, 4}, {1, 3, 7, 9});
  for (double x : {0.0, 0.5, 2.0, 3.7, 4.0, 5.0, -1.0}) EXPECT_NEAR(line(x), 1 + 2 * x, 1e-12);
  const std::vector<double> x{0, 10, 20, 40, 80}, y{0, 1, 1.1, 5, 5.2};
  const Pchip f(x, y);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_DOUBLE_EQ(f(x[i]), y[i]);
  double prev = f(0);
  for (double t = 0; t <= 80; t += 0.25) {
    EXPECT_GE(f(t), prev - 1e-12) << t;  // no overshoot between 1 and 1.1
    prev = f(t);
  }
  EXPECT_THROW(Pchip({0, 0}, {1, 2}), Error);
  EXPECT_THROW(Pchip({0}, {1}), Error);
}

TEST(Isotonic, PoolsAdjacentViolators) {
  EXPECT_EQ(IsotonicIncreasing({1, 3, 2, 4}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(IsotonicIncreasing({5, 1, 1, 7}), (std::vector<double>{7.0 / 3, 7.0 / 3, 7.0 / 3, 7}));
  EXPECT_EQ(IsotonicIncreasing({1, 2, 3}), (std::vector<double>{1, 2, 3}));
}

TEST(DepthForForce, RecoversTheDepthOfTheExponentialLaw) {
  // The paper's Fn0(h) at 1.0 m/s, sampled at three depths.
  const auto fn0 = [](double h) { return 6025 * (std::exp(0.007269 * h) - 1); };
  const std::vector<double> depths{20, 50, 80};
  std::vector<double> f;
  for (double h : depths) f.push_back(fn0(h));
  for (double h : {10.0, 35.0, 60.0, 75.0}) {
    const SetpointDepth d = DepthForForce(depths, f, fn0(h));
    EXPECT_NEAR(d.depth_mm, h, 1.0) << h;
    EXPECT_FALSE(d.extrapolated);
  }
  const SetpointDepth beyond = DepthForForce(depths, f, fn0(95));
  EXPECT_TRUE(beyond.extrapolated);
  EXPECT_NEAR(beyond.depth_mm, 95, 3.0);
  EXPECT_THROW(DepthForForce(depths, {0, 0, 0}, 100), Error);
}

TEST(DepthForForce, NoisyNonMonotoneForcesStillGiveOneDepth) {
  const SetpointDepth d = DepthForForce({20, 50, 80}, {900, 850, 2000}, 1200);
  EXPECT_GT(d.depth_mm, 50);
  EXPECT_LT(d.depth_mm, 80);
}

}  // namespace
}  // namespace seedbed::calibration
