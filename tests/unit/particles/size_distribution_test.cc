#include "seedbed/particles/size_distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "seedbed/core/error.h"

namespace seedbed::particles {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    const Config c = Config::FromString(yaml, {}, "job.yaml");
    SizeDistribution::FromConfig(c.Child("scale"));
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

double TruncatedNormalCdf(double x, double mean, double sd, double lo, double hi) {
  const auto phi = [&](double v) { return 0.5 * std::erfc(-(v - mean) / (sd * std::sqrt(2.0))); };
  return (phi(x) - phi(lo)) / (phi(hi) - phi(lo));
}

TEST(SizeDistribution, DefaultIsUniformSixtyToHundredFiftyPercent) {
  const Config c = Config::FromString("scale: {}\n");
  const SizeDistribution d = SizeDistribution::FromConfig(c.Child("scale"));
  EXPECT_EQ(d.kind(), SizeDistribution::Kind::kUniform);
  EXPECT_EQ(d.Min(), 0.6);
  EXPECT_EQ(d.Max(), 1.5);
  EXPECT_EQ(d.Describe(), "uniform [0.6, 1.5]");
  // The defaults are written back into the resolved config.
  EXPECT_NE(c.Dump().find("distribution: uniform"), std::string::npos);
  Rng rng(1);
  double sum = 0, cube = 0;
  const int n = 100000;
  int low_half = 0;
  for (int i = 0; i < n; ++i) {
    const double s = d.Sample(rng);
    ASSERT_GE(s, 0.6);
    ASSERT_LT(s, 1.5);
    sum += s;
    cube += s * s * s;
    low_half += s < 1.05;
  }
  EXPECT_NEAR(sum / n, 1.05, 0.005);
  EXPECT_NEAR(d.Mean(), 1.05, 1e-15);
  EXPECT_NEAR(d.MeanCube(), (std::pow(1.5, 4) - std::pow(0.6, 4)) / (4 * 0.9), 1e-14);
  EXPECT_NEAR(cube / n, d.MeanCube(), 0.01 * d.MeanCube());
  EXPECT_NEAR(low_half / static_cast<double>(n), 0.5, 0.01);
}

TEST(SizeDistribution, SameSeedSameSizes) {
  const SizeDistribution d = SizeDistribution::Normal(1.0, 0.2, 0.6, 1.5);
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = d.Sample(a);
    EXPECT_EQ(x, d.Sample(b));
    differs = differs || x != d.Sample(c);
  }
  EXPECT_TRUE(differs);
}

TEST(SizeDistribution, FixedAlwaysGivesTheValue) {
  const Config c = Config::FromString("scale: {distribution: fixed, value: 1.2}\n");
  const SizeDistribution d = SizeDistribution::FromConfig(c.Child("scale"));
  Rng rng(3);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(d.Sample(rng), 1.2);
  EXPECT_DOUBLE_EQ(d.MeanCube(), 1.2 * 1.2 * 1.2);
  EXPECT_NO_THROW(c.CheckAllUsed());
  // min/max are not keys of a fixed distribution.
  const Config extra = Config::FromString("scale: {distribution: fixed, min: 0.5}\n");
  SizeDistribution::FromConfig(extra.Child("scale"));
  EXPECT_THROW(extra.CheckAllUsed(), Error);
}

TEST(SizeDistribution, TruncatedNormalMatchesItsCdf) {
  struct Case {
    double mean, sd, lo, hi;
  };
  // Centred; skewed; and far in the upper tail (mirrored sampling path).
  for (const Case& k :
       {Case{1.0, 0.2, 0.6, 1.5}, Case{0.7, 0.3, 0.6, 1.5}, Case{1.0, 0.05, 1.3, 1.5}}) {
    SCOPED_TRACE(testing::Message() << k.mean << " " << k.sd);
    const SizeDistribution d = SizeDistribution::Normal(k.mean, k.sd, k.lo, k.hi);
    Rng rng(11);
    const int n = 40000;
    std::vector<int> below(5, 0);
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double s = d.Sample(rng);
      ASSERT_GE(s, k.lo);
      ASSERT_LE(s, k.hi);
      sum += s;
      for (int q = 0; q < 5; ++q) below[q] += s < k.lo + (q + 1) * (k.hi - k.lo) / 6;
    }
    for (int q = 0; q < 5; ++q) {
      const double x = k.lo + (q + 1) * (k.hi - k.lo) / 6;
      EXPECT_NEAR(below[q] / static_cast<double>(n),
                  TruncatedNormalCdf(x, k.mean, k.sd, k.lo, k.hi), 0.01);
    }
    EXPECT_NEAR(sum / n, d.Mean(), 0.005);
  }
}

TEST(SizeDistribution, NormalDefaultsAndValidation) {
  const Config c = Config::FromString("scale: {distribution: normal}\n");
  const SizeDistribution d = SizeDistribution::FromConfig(c.Child("scale"));
  EXPECT_EQ(d.kind(), SizeDistribution::Kind::kNormal);
  EXPECT_EQ(d.Describe(), "normal (mean 1.05, sd 0.225) truncated to [0.6, 1.5]");
  EXPECT_NEAR(d.Mean(), 1.05, 1e-12);  // symmetric about the mean

  EXPECT_EQ(ErrorOf("scale: {min: 1.5, max: 0.6}\n"),
            "job.yaml: scale.min = 1.5: must be <= scale.max = 0.6");
  EXPECT_EQ(ErrorOf("scale: {min: 0, max: 1}\n"), "job.yaml: scale.min = 0: must be > 0");
  EXPECT_EQ(ErrorOf("scale: {min: -0.5}\n"), "job.yaml: scale.min = -0.5: must be > 0");
  EXPECT_EQ(ErrorOf("scale: {distribution: normal, sd: 0}\n"),
            "job.yaml: scale.sd = 0: must be > 0");
  EXPECT_EQ(ErrorOf("scale: {distribution: normal, min: 1, max: 1}\n"),
            "job.yaml: scale.min = 1: must be < scale.max = 1");
  EXPECT_EQ(ErrorOf("scale: {distribution: fixed, value: -1}\n"),
            "job.yaml: scale.value = -1: must be > 0");
  EXPECT_NE(ErrorOf("scale: {distribution: lognormal}\n").find("must be one of"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scale: {max: .nan}\n").find("finite"), std::string::npos);
  EXPECT_THROW(SizeDistribution::Uniform(2, 1), Error);
  EXPECT_THROW(SizeDistribution::Fixed(0), Error);
  EXPECT_THROW(SizeDistribution::Normal(1, -1, 0.5, 1.5), Error);
  EXPECT_NO_THROW(SizeDistribution::Uniform(1, 1));
}

}  // namespace
}  // namespace seedbed::particles
