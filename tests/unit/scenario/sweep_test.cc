// The parts of `seedbed sweep` that need no simulation (scenario/sweep.h): the standard error of
// a correlated force record, the grid and its validation, point names and file names.
#include "seedbed/scenario/sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "seedbed/core/error.h"
#include "tests/fixtures/expect_error.h"

namespace seedbed::scenario {
namespace {

// Standard error of the mean of n samples, over many independent records.
struct Coverage {
  double mean_estimate = 0;  // mean of the estimated standard errors
  double true_error = 0;     // standard deviation of the record means
};

Coverage Check(double phi, int n, int records) {
  std::mt19937_64 rng(2020);
  std::normal_distribution<double> normal(0, 1);
  std::vector<double> means, estimates;
  for (int r = 0; r < records; ++r) {
    std::vector<double> x(n);
    double state = normal(rng) / std::sqrt(1 - phi * phi);  // stationary start
    for (int i = 0; i < n; ++i) {
      state = phi * state + normal(rng);
      x[i] = 1000 + 30 * state;
    }
    double sum = 0;
    for (double v : x) sum += v;
    means.push_back(sum / n);
    estimates.push_back(MeanStandardError(x));
  }
  double m = 0, e = 0;
  for (std::size_t i = 0; i < means.size(); ++i) m += means[i] / means.size();
  for (std::size_t i = 0; i < means.size(); ++i) e += estimates[i] / means.size();
  double var = 0;
  for (double v : means) var += (v - m) * (v - m) / (means.size() - 1);
  return {e, std::sqrt(var)};
}

TEST(MeanStandardError, WhiteNoiseGivesSigmaOverRootN) {
  const Coverage c = Check(0.0, 100, 2000);
  // sigma of the samples: 30 N -> 3 N for 100 samples.
  EXPECT_NEAR(c.true_error, 3.0, 0.15);
  EXPECT_NEAR(c.mean_estimate, c.true_error, 0.1 * c.true_error);
}

TEST(MeanStandardError, CorrelatedRecordsGetFewerEffectiveSamples) {
  // AR(1) with phi = 0.6: n_eff = n (1 - phi) / (1 + phi) = n / 4, so twice sigma / sqrt(n).
  const Coverage c = Check(0.6, 200, 2000);
  const double naive = 30 / std::sqrt(1 - 0.36) / std::sqrt(200.0);
  EXPECT_NEAR(c.true_error / naive, 2.0, 0.15);
  EXPECT_NEAR(c.mean_estimate, c.true_error, 0.12 * c.true_error);
  double n_eff = 0;
  std::vector<double> x(200);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0, 1);
  double state = 0;
  for (double& v : x) v = state = 0.6 * state + normal(rng);
  MeanStandardError(x, &n_eff);
  EXPECT_GT(n_eff, 25);
  EXPECT_LT(n_eff, 90);
}

TEST(MeanStandardError, ConstantRecordHasZeroErrorAndShortOnesAreRefused) {
  double n_eff = 0;
  EXPECT_EQ(MeanStandardError(std::vector<double>(10, 5.0), &n_eff), 0.0);
  EXPECT_EQ(n_eff, 10.0);
  EXPECT_ERROR(MeanStandardError(std::vector<double>{1.0}), "at least 2 samples");
}

TEST(SweepGrid, DefaultsAreThePapersGridAndAreRecorded) {
  const Config root = Config::FromString("seed: 1\n");
  const SweepGrid g = SweepGrid::FromConfig(root);
  EXPECT_EQ(g.depths_mm, (std::vector<double>{0, 20, 40, 60, 80, 100, 120}));
  EXPECT_EQ(g.speeds_mps, (std::vector<double>{0.4, 0.6, 0.8, 1.0, 1.2, 1.4}));
  EXPECT_NE(root.Dump().find("speeds_mps"), std::string::npos);
}

TEST(SweepGrid, BadGridsNameTheKey) {
  auto grid = [](const std::string& yaml) {
    return SweepGrid::FromConfig(Config::FromString(yaml));
  };
  EXPECT_ERROR(grid("sweep: {depths_mm: []}"), "sweep.depths_mm: empty list");
  EXPECT_ERROR(grid("sweep: {depths_mm: [0, -5]}"), "sweep.depths_mm: -5: must be >= 0");
  EXPECT_ERROR(grid("sweep: {speeds_mps: [0.6, 0]}"), "sweep.speeds_mps: 0: must be > 0");
  EXPECT_ERROR(grid("sweep: {speeds_mps: [0.6, 1.0, 0.6]}"),
               "sweep.speeds_mps: 0.6 is given twice");
  EXPECT_ERROR(grid("sweep: {depths_mm: [.nan]}"), "depths_mm");
}

TEST(SweepNames, PointsAndFilesAreNamedByDepthAndSpeed) {
  EXPECT_EQ(PointName(40, 1.0), "h40mm_v1mps");
  EXPECT_EQ(PointName(12.5, 0.45), "h12.5mm_v0.45mps");
  EXPECT_NE(PointName(20, 0.6), PointName(20, 0.6000001));
  const SweepPaths p = SweepPaths::For("out/s.h5", "");
  EXPECT_EQ(p.csv, "out/s.csv");
  EXPECT_EQ(p.bed, "out/s_bed.h5");
  EXPECT_EQ(p.points_dir, "out/s_points");
  EXPECT_EQ(p.config, "out/s_points/config.yaml");
  EXPECT_EQ(p.PassFile("h40mm_v1mps"), "out/s_points/h40mm_v1mps.h5");
  EXPECT_EQ(SweepPaths::For("out/s.h5", "beds/b.h5").bed, "beds/b.h5");
  EXPECT_ERROR(SweepPaths::For("out/sweep", ""), "must end in .h5");
}

}  // namespace
}  // namespace seedbed::scenario
