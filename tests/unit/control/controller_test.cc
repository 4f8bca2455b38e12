#include "experiments/control/controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "experiments/control/fuzzy_controller.h"
#include "experiments/control/pid_controller.h"
#include "seedbed/core/config.h"
#include "seedbed/core/error.h"

namespace seedbed::experiments {
namespace {

// Feeds a constant force for `samples` samples; returns the drives issued.
std::vector<double> Feed(Controller& c, double force, double setpoint, int samples, double t0 = 0) {
  std::vector<double> drives;
  for (int k = 0; k < samples; ++k) {
    auto out = c.Update({t0 + k * c.SamplePeriod_s(), force, setpoint});
    if (out.drive_s) drives.push_back(*out.drive_s);
  }
  return drives;
}

TEST(FuzzyController, ErrorAndChangeAndScaling) {
  FuzzyOptions o;
  o.ke_per_N = 0.01;
  o.kec_per_N = 0.02;
  FuzzyController c(o);
  auto a = c.Update({0.0, 1200, 1000});
  EXPECT_DOUBLE_EQ(a.e_N, 200);
  EXPECT_DOUBLE_EQ(a.ec_N, 0);  // first sample
  EXPECT_DOUBLE_EQ(a.e_norm, 2.0);
  auto b = c.Update({0.025, 1150, 1000});
  EXPECT_DOUBLE_EQ(b.e_N, 150);
  EXPECT_DOUBLE_EQ(b.ec_N, -50);
  EXPECT_DOUBLE_EQ(b.ec_norm, -1.0);
  // e = PS 0.5 / PM 0.5 (1.5), ec = NS: cells (PS,NS)=ZO, (PM,NS)=NS -> -0.5.
  EXPECT_DOUBLE_EQ(b.output, -0.5);
  c.Reset();
  EXPECT_DOUBLE_EQ(c.Update({0.0, 900, 1000}).ec_N, 0);
}

TEST(FuzzyController, ForceBelowSetPointDrivesDeeperAboveDrivesShallower) {
  FuzzyController below{FuzzyOptions{}};
  const auto d1 = Feed(below, 500, 2200, 80);
  ASSERT_EQ(d1.size(), 1u);  // one decision at the end of the first period
  EXPECT_GT(d1[0], 0);
  FuzzyController above{FuzzyOptions{}};
  const auto d2 = Feed(above, 3500, 2200, 80);
  ASSERT_EQ(d2.size(), 1u);
  EXPECT_LT(d2[0], 0);
  // Drive time: C0 of a period of the same label, e.g. row NB with ec = ZO -> PM -> c2 = 1 s,
  // except the first sample (ec = 0 too): all PM.
  EXPECT_DOUBLE_EQ(d1[0], 1.0);
  FuzzyController at{FuzzyOptions{}};
  EXPECT_TRUE(Feed(at, 2200, 2200, 400).empty());
}

TEST(FuzzyController, OneSampleForceSpikeDoesNotMoveTheRod) {
  for (double spike : {-5000.0, -1500.0, 1500.0, 8000.0}) {
    for (int at : {0, 40, 78, 79}) {
      FuzzyController c{FuzzyOptions{}};
      int drives = 0;
      for (int k = 0; k < 400; ++k) {
        const double f = 1000 + (k % 80 == at && k < 80 ? spike : 0.0);
        drives += c.Update({k * 0.025, f, 1000}).drive_s.has_value();
      }
      EXPECT_EQ(drives, 0) << "spike " << spike << " at sample " << at;
    }
  }
}

TEST(PidController, SignConventionSaturationAndDeadBand) {
  PidOptions o;
  o.kp_per_N = 1e-3;
  o.ki_per_Ns = 0;
  o.kd_s_per_N = 0;
  PidController c(o);
  auto a = c.Update({0, 1500, 2000});  // 500 N below: duty 0.5 deeper
  ASSERT_TRUE(a.drive_s.has_value());
  EXPECT_DOUBLE_EQ(a.output, 0.5);
  EXPECT_DOUBLE_EQ(*a.drive_s, 0.5 * 0.025);
  auto b = c.Update({0.025, 5000, 2000});  // far above: saturated shallower
  EXPECT_DOUBLE_EQ(b.output, -1.0);
  o.dead_band_N = 100;
  PidController d(o);
  EXPECT_DOUBLE_EQ(d.Update({0, 2050, 2000}).output, 0.0);
}

TEST(PidController, IntegralRemovesOffsetAndDoesNotWindUp) {
  PidOptions o;
  o.kp_per_N = 0;
  o.ki_per_Ns = 1e-3;
  PidController c(o);
  double u = 0;
  for (int k = 0; k < 40; ++k) u = c.Update({k * 0.025, 1900, 2000}).output;  // 1 s, 100 N
  EXPECT_NEAR(u, 0.1, 1e-12);
  // Saturate for a long time, then reverse the error: the output turns at once.
  for (int k = 0; k < 4000; ++k) c.Update({1 + k * 0.025, 0, 2000});
  double after = 0;
  for (int k = 0; k < 40; ++k) after = c.Update({101 + k * 0.025, 4000, 2000}).output;
  EXPECT_LT(after, 0.0);
}

TEST(MakeController, TypesAndErrors) {
  EXPECT_EQ(MakeController(Config::FromString("type: fuzzy\n"))->Name(), "fuzzy");
  EXPECT_EQ(MakeController(Config::FromString("type: pid\n"))->Name(), "pid");
  EXPECT_EQ(MakeController(Config::FromString("type: constant\n"))->Name(), "constant");
  EXPECT_THROW(MakeController(Config::FromString("type: bangbang\n")), Error);
  try {
    MakeController(Config::FromString("sample_period_s: 0.03\n", {}, "c.yaml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a whole multiple"), std::string::npos) << e.what();
  }
  try {
    MakeController(Config::FromString("fuzzy:\n  rules: []\n", {}, "c.yaml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rule table is empty"), std::string::npos) << e.what();
  }
}

TEST(ConstantPositionController, NeverMoves) {
  ConstantPositionController c(0.025);
  EXPECT_TRUE(Feed(c, 0, 2200, 1000).empty());
  EXPECT_TRUE(Feed(c, 9000, 2200, 1000).empty());
}

}  // namespace
}  // namespace seedbed::experiments
