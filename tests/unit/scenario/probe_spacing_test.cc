// NearestProbeSpacing (scenario/compaction.h): the distance `compact` compares with six probe
// diameters, between probes and, across a periodic slice, their images.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "seedbed/scenario/compaction.h"

namespace seedbed::scenario {
namespace {

TEST(ProbeSpacing, StaggeredRowsOfAPeriodicSliceMeetTheirImages) {
  // The default layout: rows at a quarter and three quarters of a 70 mm slice, 26 mm apart
  // along the track. Across the seam the next row is also 35 mm away.
  const double w = 0.07;
  const std::vector<double> x{0.100, 0.126, 0.152};
  const std::vector<double> y{0.25 * w, 0.75 * w, 0.25 * w};
  EXPECT_NEAR(NearestProbeSpacing(x, y, w), std::hypot(0.026, 0.035), 1e-15);
  // Without the period the same probes are as far apart (the rows are half a width apart).
  EXPECT_NEAR(NearestProbeSpacing(x, y, 0), std::hypot(0.026, 0.035), 1e-15);
}

TEST(ProbeSpacing, AnImageCanBeNearerThanEveryOtherProbe) {
  // Two probes near the two edges of a 50 mm slice: 44 mm apart directly, 6 mm across the seam.
  const std::vector<double> x{0.2, 0.2};
  const std::vector<double> y{0.003, 0.047};
  EXPECT_NEAR(NearestProbeSpacing(x, y, 0.05), 0.006, 1e-15);
  EXPECT_NEAR(NearestProbeSpacing(x, y, 0), 0.044, 1e-15);
}

TEST(ProbeSpacing, ASingleProbeIsItsOwnImageAwayOrAlone) {
  const std::vector<double> x{0.3}, y{0.02};
  EXPECT_DOUBLE_EQ(NearestProbeSpacing(x, y, 0.07), 0.07);
  EXPECT_EQ(NearestProbeSpacing(x, y, 0), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace seedbed::scenario
