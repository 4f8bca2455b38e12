#include "experiments/control/statistical_layer.h"

#include <gtest/gtest.h>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"

namespace seedbed::experiments {
namespace {

StatisticsOptions Paper() {
  StatisticsOptions o;  // dt = 0.025 s, dT = 2 s, M = 80
  o.dead_band_s = 0.25;
  return o;
}

TEST(StatisticalLayer, WeightsAreFractionsOfThePeriod) {
  const StatisticsOptions o = Paper();
  EXPECT_DOUBLE_EQ(o.Weight(Label::kPB), 2.0);
  EXPECT_DOUBLE_EQ(o.Weight(Label::kPM), 1.0);
  EXPECT_DOUBLE_EQ(o.Weight(Label::kPS), 0.5);
  EXPECT_DOUBLE_EQ(o.Weight(Label::kZO), 0.0);
  EXPECT_DOUBLE_EQ(o.Weight(Label::kNS), -0.5);
  EXPECT_DOUBLE_EQ(o.Weight(Label::kNM), -1.0);
  EXPECT_DOUBLE_EQ(o.Weight(Label::kNB), -2.0);
  EXPECT_EQ(o.SamplesPerPeriod(), 80);
  StatisticsOptions d;
  EXPECT_DOUBLE_EQ(d.DeadBand_s(), 0.25);  // default c1 / 2
}

TEST(StatisticalLayer, RollingMeanOverTheLastMWeights) {
  StatisticsOptions o = Paper();
  o.period_s = 0.1;     // M = 4
  o.dead_band_s = 100;  // never move: only the window arithmetic is under test
  StatisticalLayer s(o);
  // Weights: c1 = 0.025, c2 = 0.05, c3 = 0.1.
  const Label seq[] = {Label::kPB, Label::kPM, Label::kNS, Label::kZO,
                       Label::kNB, Label::kPS, Label::kPS, Label::kPS};
  const double w[] = {0.1, 0.05, -0.025, 0.0, -0.1, 0.025, 0.025, 0.025};
  for (int k = 0; k < 8; ++k) {
    const auto step = s.Push(seq[k]);
    EXPECT_DOUBLE_EQ(step.weight_s, w[k]);
    double sum = 0;  // the window starts with zeros
    for (int i = std::max(0, k - 3); i <= k; ++i) sum += w[i];
    EXPECT_NEAR(step.c0_s, sum / 4, 1e-15) << "sample " << k;
    EXPECT_FALSE(step.drive_s.has_value());
  }
}

TEST(StatisticalLayer, PeriodEndRuleDrivesC0SecondsBeyondTheDeadBand) {
  StatisticalLayer s(Paper());
  // 80 samples: 40 PM (1 s) and 40 ZO -> C0 = 0.5 s at the period end.
  for (int k = 0; k < 79; ++k) {
    EXPECT_FALSE(s.Push(k < 40 ? Label::kPM : Label::kZO).drive_s.has_value()) << k;
  }
  auto end = s.Push(Label::kZO);
  ASSERT_TRUE(end.drive_s.has_value());
  EXPECT_DOUBLE_EQ(*end.drive_s, 0.5);
  // Next period: 80 NS (-0.5 s) -> C0 = -0.5 s, decided at sample 160 only.
  for (int k = 0; k < 79; ++k) EXPECT_FALSE(s.Push(Label::kNS).drive_s.has_value());
  end = s.Push(Label::kNS);
  ASSERT_TRUE(end.drive_s.has_value());
  EXPECT_DOUBLE_EQ(*end.drive_s, -0.5);
  // Inside the dead band: 20 PS of 80 -> C0 = 0.125 s < 0.25 s.
  for (int k = 0; k < 80; ++k) {
    EXPECT_FALSE(s.Push(k < 20 ? Label::kPS : Label::kZO).drive_s.has_value());
  }
}

TEST(StatisticalLayer, OneSampleSpikeDoesNotMove) {
  StatisticalLayer s(Paper());
  // The largest weight for one sample, at the worst moment (the last of a period).
  for (int k = 0; k < 79; ++k) s.Push(Label::kZO);
  const auto step = s.Push(Label::kNB);
  EXPECT_DOUBLE_EQ(step.c0_s, -2.0 / 80);
  EXPECT_FALSE(step.drive_s.has_value());
}

TEST(StatisticalLayer, GainAndCap) {
  StatisticsOptions o = Paper();
  o.drive_gain = 3;
  o.max_drive_s = 1.2;
  StatisticalLayer s(o);
  std::optional<double> d;
  for (int k = 0; k < 80; ++k) d = s.Push(Label::kPM).drive_s;
  ASSERT_TRUE(d.has_value());
  EXPECT_DOUBLE_EQ(*d, 1.2);  // 3 * 1 s capped
}

TEST(StatisticalLayer, RollingThresholdRuleHoldsOff) {
  StatisticsOptions o = Paper();
  o.rule = StatisticsOptions::Rule::kRollingThreshold;
  o.dead_band_s = 0.5;
  StatisticalLayer s(o);
  int first = -1, second = -1;
  for (int k = 0; k < 400 && second < 0; ++k) {
    if (s.Push(Label::kPB).drive_s) (first < 0 ? first : second) = k;
  }
  // C0 = 2 (k + 1) / 80 > 0.5 first at k = 20; the next move no earlier than 80 samples later.
  EXPECT_EQ(first, 20);
  EXPECT_EQ(second, 100);
}

TEST(StatisticalLayer, PeriodMustBeAWholeNumberOfSamples) {
  Config c = Config::FromString("period_s: 2.01\n", {}, "ctl.yaml");
  try {
    StatisticsOptions::FromConfig(c, 0.025);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("not a whole multiple of the sample period"), std::string::npos) << m;
    EXPECT_NE(m.find("ctl.yaml"), std::string::npos) << m;
  }
  Config ok = Config::FromString("period_s: 2.0\n");
  EXPECT_EQ(StatisticsOptions::FromConfig(ok, 0.01).SamplesPerPeriod(), 200);
  Config w = Config::FromString("weight_fractions: [0.5, 0.25, 1.0]\n");
  EXPECT_THROW(StatisticsOptions::FromConfig(w, 0.025), Error);
}

}  // namespace
}  // namespace seedbed::experiments
