#include "calibration/fit/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "seedbed/core/error.h"

namespace seedbed::calibration {
namespace {

// An exponential fit with given coefficients and standard errors over depths 0..120 mm.
CurveFit Exp(double a, double b, double se_a, double se_b) {
  CurveFit f;
  f.model = CurveModel::kExponential;
  f.label = "Fn0(h) at v = 1 m/s";
  f.params = {a, b};
  f.std_errors = {se_a, se_b};
  f.covariance = Eigen::Matrix2d{{se_a * se_a, 0}, {0, se_b * se_b}};
  f.data.x_name = "depth_mm";
  f.data.y_name = "Fn0_N";
  f.data.x = {0, 20, 40, 60, 80, 100, 120};
  for (double h : f.data.x) f.data.y.push_back(f(h)), f.fitted.push_back(f(h));
  f.residuals.assign(7, 0.0);
  f.n_points = 7;
  f.dof = 5;
  return f;
}

SweepFit One(const CurveFit& f) {
  SweepFit s;
  s.input = std::string("sweep.csv");
  s.fn0_vs_depth.push_back({1.0, f});
  return s;
}

TEST(CompareSweepFits, CoefficientToleranceIsInReferenceStandardErrors) {
  const CurveFit ref = Exp(6000, 0.0072, 100, 1e-4);
  RegressionTolerance tol;
  tol.curve_rel = 1;  // curves never limit here
  EXPECT_TRUE(CompareSweepFits(One(ref), One(Exp(6000 + 299, 0.0072, 100, 1e-4)), tol).ok);
  // A new fit with larger standard errors does not widen the tolerance.
  EXPECT_FALSE(CompareSweepFits(One(ref), One(Exp(6000 + 301, 0.0072, 1000, 1e-4)), tol).ok);
  const FitComparison bad =
      CompareSweepFits(One(ref), One(Exp(6000 + 301, 0.0072, 100, 1e-4)), tol);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.failures, 1);
  EXPECT_NE(bad.report.find("[FAIL] Fn0(h) at v = 1 m/s"), std::string::npos) << bad.report;
  EXPECT_NE(bad.report.find("<-- beyond 3 se"), std::string::npos) << bad.report;
  EXPECT_NE(bad.report.find("6000 (100)"), std::string::npos) << bad.report;
  EXPECT_NE(bad.report.find("6301 (100)"), std::string::npos) << bad.report;
}

TEST(CompareSweepFits, CurveToleranceIsRelativePlusAFloor) {
  const CurveFit ref = Exp(6000, 0.0072, 1e9, 1e9);  // coefficients never limit here
  RegressionTolerance tol;
  tol.curve_rel = 0.05;
  tol.curve_floor = 0;
  // 4 % higher everywhere passes, 6 % fails (at every point but h = 0, where both are 0).
  EXPECT_TRUE(CompareSweepFits(One(ref), One(Exp(6000 * 1.04, 0.0072, 1e9, 1e9)), tol).ok);
  const FitComparison bad =
      CompareSweepFits(One(ref), One(Exp(6000 * 1.06, 0.0072, 1e9, 1e9)), tol);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.report.find("<-- beyond +-"), std::string::npos) << bad.report;
  // The floor alone allows 1 % of the largest value (8300 N at 120 mm) everywhere: 83 N.
  RegressionTolerance floor = tol;
  floor.curve_rel = 0.0;
  floor.curve_floor = 0.01;
  EXPECT_TRUE(CompareSweepFits(One(ref), One(Exp(6000 * 1.009, 0.0072, 1e9, 1e9)), floor).ok);
  EXPECT_FALSE(CompareSweepFits(One(ref), One(Exp(6000 * 1.011, 0.0072, 1e9, 1e9)), floor).ok);
}

TEST(CompareSweepFits, GroupsMustMatch) {
  const CurveFit f = Exp(6000, 0.0072, 100, 1e-4);
  SweepFit a = One(f), b = One(f);
  b.fn0_vs_depth[0].key = 1.2;
  b.fn0_vs_depth[0].fit.label = "Fn0(h) at v = 1.2 m/s";
  const FitComparison c = CompareSweepFits(a, b);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.failures, 2);
  EXPECT_NE(c.report.find("Fn0(h) at v = 1 m/s: in the reference, missing from the current fit"),
            std::string::npos);
  EXPECT_NE(c.report.find("new in the current fit (fn0_vs_depth speed_mps = 1.2"),
            std::string::npos);
  SweepFit with_power = One(f);
  with_power.sc_vs_fn0 = f;
  EXPECT_NE(CompareSweepFits(with_power, a).report.find("SC(Fn0): in the reference, missing"),
            std::string::npos);
  EXPECT_TRUE(CompareSweepFits(a, a).ok);
  EXPECT_EQ(CompareSweepFits(a, a).curves, 1);
}

TEST(CompareSweepFits, BadTolerancesAreRefused) {
  const SweepFit a = One(Exp(6000, 0.0072, 100, 1e-4));
  RegressionTolerance tol;
  tol.curve_rel = -1;
  EXPECT_THROW(CompareSweepFits(a, a, tol), Error);
  tol = {};
  tol.curve_points = 1;
  EXPECT_THROW(CompareSweepFits(a, a, tol), Error);
}

}  // namespace
}  // namespace seedbed::calibration
