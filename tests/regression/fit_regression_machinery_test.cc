// The regression machinery itself: regeneration, a passing comparison, and failures that carry
// the old and new coefficients and curves.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "tests/regression/fit_regression.h"

namespace seedbed::calibration::regression {
namespace {

class FitRegressionMachinery : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("seedbed_fit_regression_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  FitRegressionCase Case(std::function<Sweep()> make) const {
    FitRegressionCase c;
    c.name = "machinery";
    c.make_sweep = std::move(make);
    c.reference_dir = dir_.string();
    return c;
  }
  static Sweep Stored() {
    return ReadSweepCsv(SEEDBED_SOURCE_DIR "/tests/regression/data/csv_sweep.csv");
  }
  std::filesystem::path dir_;
};

TEST_F(FitRegressionMachinery, TheWrittenReferenceThenPasses) {
  FitRegressionCase c = Case(Stored);
  EXPECT_FALSE(std::filesystem::exists(c.ReferencePath()));
  EXPECT_EQ(WriteReference(c), c.ReferencePath());
  ASSERT_TRUE(std::filesystem::exists(c.ReferencePath()));
  const SweepFit stored = ReadFitJson(c.ReferencePath());
  EXPECT_EQ(stored.fn0_vs_depth.size(), 3u);
  EXPECT_EQ(stored.fn0_vs_speed.size(), 6u);
  RunFitRegression(c, RegressionMode::kCompare);  // no failure: identical fits
  EXPECT_FALSE(HasFailure());
}

TEST_F(FitRegressionMachinery, AChangedSweepFailsWithOldAndNewCoefficientsAndCurves) {
  FitRegressionCase c = Case(Stored);
  WriteFitJson(FitSweep(Stored()), c.ReferencePath());
  // A "physics change": Fn0 8 % higher at 1.0 m/s.
  c.make_sweep = [] {
    Sweep s = Stored();
    for (std::size_t i = 0; i < s.Size(); ++i) {
      if (s.speed_mps[i] == 1.0) s.fn0_N[i] *= 1.08;
    }
    return s;
  };
  EXPECT_NONFATAL_FAILURE(RunFitRegression(c, RegressionMode::kCompare),
                          "[FAIL] Fn0(h) at v = 1 m/s");
  EXPECT_NONFATAL_FAILURE(RunFitRegression(c, RegressionMode::kCompare), kRegenerateCommand);

  const SweepFit reference = ReadFitJson(c.ReferencePath());
  const SweepFit current = FitSweep(c.make_sweep());
  const FitComparison cmp = CompareSweepFits(reference, current, c.tolerance);
  EXPECT_FALSE(cmp.ok);
  // Only Fn0(h) at 1.0 m/s moves beyond the default tolerance: the lines Fn0(v) through three
  // speeds move by about a third of the 8 % (within 5 %), the other curves not at all.
  EXPECT_EQ(cmp.curves, 13);
  EXPECT_EQ(cmp.failures, 1);
  // Old and new coefficients (as printed: 6 significant digits) and curve values.
  const auto& ref_fit = reference.fn0_vs_depth[1].fit;
  const auto& cur_fit = current.fn0_vs_depth[1].fit;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g (%.6g)", ref_fit.Param("a"), ref_fit.StdError("a"));
  EXPECT_NE(cmp.report.find(buf), std::string::npos) << cmp.report;
  std::snprintf(buf, sizeof buf, "%.6g (%.6g)", cur_fit.Param("a"), cur_fit.StdError("a"));
  EXPECT_NE(cmp.report.find(buf), std::string::npos) << cmp.report;
  std::snprintf(buf, sizeof buf, "%.6g", ref_fit(120));
  EXPECT_NE(cmp.report.find(buf), std::string::npos) << cmp.report;
  std::snprintf(buf, sizeof buf, "%.6g", cur_fit(120));
  EXPECT_NE(cmp.report.find(buf), std::string::npos) << cmp.report;
  EXPECT_NE(cmp.report.find("[ok]   SC(h) at v = 1 m/s"), std::string::npos) << cmp.report;
  EXPECT_NE(cmp.report.find("[ok]   Fn0(v) at h = 120 mm"), std::string::npos) << cmp.report;
  EXPECT_NE(cmp.report.find("13 curves compared, 1 failed"), std::string::npos) << cmp.report;
  // A tighter curve tolerance catches the lines too.
  RegressionTolerance tight = c.tolerance;
  tight.curve_rel = 0.01;
  EXPECT_GE(CompareSweepFits(reference, current, tight).failures, 1 + 6);
}

TEST_F(FitRegressionMachinery, AMissingReferenceOrGroupFails) {
  FitRegressionCase c = Case(Stored);
  EXPECT_NONFATAL_FAILURE(RunFitRegression(c, RegressionMode::kCompare), "no reference");
  WriteFitJson(FitSweep(Stored()), c.ReferencePath());
  // The sweep lost its 1.4 m/s runs: those fits are missing, and Fn0(v) is refitted.
  c.make_sweep = [] {
    Sweep s = Stored(), t;
    t.origin = s.origin;
    for (std::size_t i = 0; i < s.Size(); ++i) {
      if (s.speed_mps[i] == 1.4) continue;
      t.speed_mps.push_back(s.speed_mps[i]);
      t.depth_mm.push_back(s.depth_mm[i]);
      t.fn0_N.push_back(s.fn0_N[i]);
      t.sc_kPa.push_back(s.sc_kPa[i]);
      t.sc_std_kPa.push_back(s.sc_std_kPa[i]);
    }
    return t;
  };
  EXPECT_NONFATAL_FAILURE(RunFitRegression(c, RegressionMode::kCompare),
                          "Fn0(h) at v = 1.4 m/s: in the reference, missing from the current fit");
}

}  // namespace
}  // namespace seedbed::calibration::regression
