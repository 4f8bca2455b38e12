#include <gtest/gtest.h>

#include <cmath>

#include "experiments/control/closed_loop.h"
#include "experiments/plants/random_fields.h"

namespace seedbed::experiments {
namespace {

TimeSeries Series(const std::vector<double>& force, const std::vector<double>& rod) {
  TimeSeries s;
  for (std::size_t k = 0; k < force.size(); ++k) {
    s.time_s.push_back(0.1 * static_cast<double>(k + 1));
    s.travel_m.push_back(0.1 * static_cast<double>(k + 1));
    s.force_N.push_back(force[k]);
    s.setpoint_N.push_back(1000);
    s.rod_mm.push_back(rod[k]);
    s.drive_cmd_s.push_back(0);
    s.depth_mm.push_back(kNaN);
  }
  return s;
}

TEST(ClosedLoopMetrics, BandIaeTravelReversalsContact) {
  RunOptions o;
  o.setpoint = {{0, 1000}};
  o.contact_force_N = 300;
  o.contact_hold_s = 0.15;  // two samples of 0.1 s after the first
  // A one-sample blip above 300 N is not contact; contact starts at sample 3.
  const std::vector<double> f = {0, 400, 0, 500, 800, 1200, 1400, 900, 1000, 1000};
  const std::vector<double> z = {10, 10, 11, 12, 12, 11, 11, 12, 12, 12};
  TimeSeries s = Series(f, z);
  s.drive_cmd_s[2] = 0.5;
  s.drive_cmd_s[6] = -0.2;
  const Metrics m = ComputeMetrics(o, s, {100, 200, 300}, 0.1);
  EXPECT_DOUBLE_EQ(m.contact_time_s, 0.4);
  // From sample 3: errors -500, -200, 200, 400, -100, 0, 0 -> within 300 N: 5 of 7.
  EXPECT_DOUBLE_EQ(m.within_band_fraction, 5.0 / 7.0);
  EXPECT_NEAR(m.iae_Ns, 0.1 * (500 + 200 + 200 + 400 + 100), 1e-9);
  // First inside the band at sample 4 (-200 N): then 5 of 6 inside.
  EXPECT_DOUBLE_EQ(m.reach_time_s, 0.5);
  EXPECT_DOUBLE_EQ(m.within_band_after_reach_fraction, 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.rod_travel_mm, 4);
  EXPECT_EQ(m.rod_reversals, 2);  // up, down, up
  EXPECT_EQ(m.moves, 2);
  EXPECT_DOUBLE_EQ(m.sc_mean_kPa, 200);
  EXPECT_DOUBLE_EQ(m.sc_std_kPa, 100);
  EXPECT_DOUBLE_EQ(m.sc_cv_percent, 50);
}

TEST(ClosedLoopMetrics, ContactFromDepthWhenThePlantReportsIt) {
  RunOptions o;
  o.setpoint = {{0, 1000}};
  TimeSeries s = Series({0, 0, 900, 1000}, {1, 1, 1, 1});
  s.depth_mm = {-5, 2, 3, 4};
  EXPECT_DOUBLE_EQ(ComputeMetrics(o, s, {1, 2}, 0.1).contact_time_s, 0.2);
}

TEST(RandomFields, GaussMarkovHasUnitVarianceAndItsCorrelation) {
  // 100 km at a 5 m correlation length: about 10^4 independent stretches, so the tolerances
  // below are about four standard errors.
  GaussMarkovProfile p(Rng(7), 100000, 5, 0.5);
  double s1 = 0, s2 = 0, c = 0;
  int n = 0;
  for (double x = 0; x + 5 <= 100000; x += 0.5, ++n) {
    s1 += p(x);
    s2 += p(x) * p(x);
    c += p(x) * p(x + 5);
  }
  EXPECT_NEAR(s1 / n, 0, 0.04);
  EXPECT_NEAR(s2 / n, 1, 0.06);
  EXPECT_NEAR(c / n, std::exp(-1.0), 0.06);
  // Same seed, same profile; interpolation between grid points.
  GaussMarkovProfile q(Rng(7), 100000, 5, 0.5);
  EXPECT_DOUBLE_EQ(p(123.4), q(123.4));
  EXPECT_DOUBLE_EQ(p(10.25), 0.5 * (p(10.0) + p(10.5)));
}

TEST(RandomFields, StepProfileRampsBetweenLevels) {
  StepProfile s(Rng(3), 1000, 50, 4);
  const auto& starts = s.ChangePositions();
  ASSERT_GT(starts.size(), 5u);
  EXPECT_LT(starts.size(), 40u);
  for (std::size_t k = 1; k < starts.size(); ++k) EXPECT_GE(starts[k] - starts[k - 1], 4.0);
  const double x = starts[2];
  const double before = s(x - 1e-9), after = s(x + 4);
  EXPECT_NEAR(s(x + 2), 0.5 * (before + after), 1e-6);
  EXPECT_DOUBLE_EQ(s(x + 4.5), after);
}

}  // namespace
}  // namespace seedbed::experiments
