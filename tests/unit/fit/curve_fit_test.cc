#include "calibration/fit/curve_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "calibration/fit/response_surface.h"
#include "seedbed/core/error.h"
#include "seedbed/core/rng.h"
#include "tests/unit/fit/paper_data.h"

namespace seedbed::calibration {
namespace {

using fit_testing::Depths;
using fit_testing::Sample;

// The message of the seedbed::Error that `f` throws ("" and a test failure if none).
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a seedbed::Error";
  return "";
}

#define EXPECT_ERROR(expr, text)                                          \
  do {                                                                    \
    const std::string msg_ = ErrorOf([&] { (void)(expr); });              \
    EXPECT_NE(msg_.find(text), std::string::npos) << "message: " << msg_; \
  } while (false)

struct PaperCurve {
  ExponentialCurve curve;
  ExponentialSign sign;
  const char* y_name;
};

std::vector<PaperCurve> PaperCurves() {
  std::vector<PaperCurve> out;
  const auto paper = ResponseSurface::Paper();
  for (const auto& c : paper.Fn0Curves()) out.push_back({c, ExponentialSign::kPositive, "Fn0_N"});
  for (const auto& c : paper.SCCurves()) out.push_back({c, ExponentialSign::kNegative, "SC_kPa"});
  return out;
}

CurveData Exact(const ExponentialCurve& c, const std::vector<double>& depths) {
  CurveData d;
  d.x_name = "depth_mm";
  for (double h : depths) d.x.push_back(h), d.y.push_back(c(h));
  return d;
}

TEST(CurveFit, ExactPaperCurvesAreRecoveredToRoundOff) {
  for (const auto& pc : PaperCurves()) {
    CurveFit fit = FitExponential(Exact(pc.curve, Depths(20)), pc.sign, "exact");
    EXPECT_NEAR(fit.Param("a"), pc.curve.a, 1e-7 * std::abs(pc.curve.a));
    EXPECT_NEAR(fit.Param("b"), pc.curve.b, 1e-7 * std::abs(pc.curve.b));
    EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
    EXPECT_EQ(fit.n_points, 7);
    EXPECT_EQ(fit.dof, 5);
  }
}

// The paper's six curves from 7 depths (0..120 mm, as its figures) with 2 % multiplicative
// noise: each coefficient within 3 standard errors of the paper's, R^2 as high as the paper's.
// The error models that describe such noise: proportional scatter, or the known sigma.
TEST(CurveFit, NoisyPaperCurvesAreRecoveredWithinTheirStandardErrors) {
  for (bool known_sigma : {false, true}) {
    FitOptions opt;
    opt.error_model = ErrorModel::kProportional;
    int stream = 0;
    for (const auto& pc : PaperCurves()) {
      Rng rng = Rng::Stream(2020, stream++);
      CurveFit fit = FitExponential(Sample(pc.curve, Depths(20), 0.02, rng, pc.y_name, known_sigma),
                                    pc.sign, "noisy", opt);
      SCOPED_TRACE(::testing::Message() << pc.y_name << " v = " << pc.curve.speed_mps);
      EXPECT_LT(std::abs(fit.Param("a") - pc.curve.a), 3 * fit.StdError("a"));
      EXPECT_LT(std::abs(fit.Param("b") - pc.curve.b), 3 * fit.StdError("b"));
      // The errors are those of 2 % data, not vanishing and not absurd.
      EXPECT_GT(fit.StdError("a"), 0.002 * std::abs(pc.curve.a));
      EXPECT_LT(fit.StdError("a"), 0.2 * std::abs(pc.curve.a));
      EXPECT_GT(fit.r_squared, 0.98);
      EXPECT_EQ(fit.weighting, known_sigma ? Weighting::kSigmaAbsolute : Weighting::kProportional);
      EXPECT_EQ(fit.n_points, 6);  // no h = 0 point: there the form and its scatter are 0
      for (std::size_t i = 0; i < fit.data.x.size(); ++i) {
        EXPECT_DOUBLE_EQ(fit.residuals[i], fit.data.y[i] - fit(fit.data.x[i]));
        EXPECT_DOUBLE_EQ(fit.fitted[i], fit(fit.data.x[i]));
      }
    }
  }
}

// Coverage of the 2-standard-error interval over many seeds, against what the error model
// predicts: Student's t with n - p degrees of freedom when the scatter is estimated from the
// residuals, the normal distribution when sigma is known. Pooled over the six curves.
TEST(CurveFit, StandardErrorsAreHonest) {
  constexpr int kSeeds = 300;
  struct Case {
    const char* what;
    FitOptions options;
    bool additive;    // homoscedastic noise (2 % of the curve's value at 120 mm) or 2 % of y
    bool with_sigma;  // pass the true sigma
    double expected;
  };
  FitOptions constant, proportional, absolute;
  proportional.error_model = ErrorModel::kProportional;
  const std::vector<Case> cases = {
      // 7 depths, 2 parameters: 5 degrees of freedom.
      {"constant scatter, ordinary least squares", constant, true, false,
       fit_testing::StudentCoverage(2, 5)},
      // The h = 0 point is left out: 6 points, 4 degrees of freedom.
      {"2 % scatter, proportional error model", proportional, false, false,
       fit_testing::StudentCoverage(2, 4)},
      {"2 % scatter, known sigma", absolute, false, true, fit_testing::NormalCoverage(2)},
  };
  for (const auto& c : cases) {
    int trials = 0, covered_a = 0, covered_b = 0;
    int curve_index = 0;
    for (const auto& pc : PaperCurves()) {
      for (int seed = 0; seed < kSeeds; ++seed) {
        Rng rng = Rng::Stream(1000 + curve_index, seed);
        CurveData d;
        if (c.additive) {
          d = Exact(pc.curve, Depths(20));
          for (double& y : d.y) y += 0.02 * std::abs(pc.curve(120)) * rng.Normal();
        } else {
          d = Sample(pc.curve, Depths(20), 0.02, rng, pc.y_name, c.with_sigma);
        }
        CurveFit fit = FitExponential(d, pc.sign, "coverage", c.options);
        ++trials;
        covered_a += std::abs(fit.Param("a") - pc.curve.a) < 2 * fit.StdError("a");
        covered_b += std::abs(fit.Param("b") - pc.curve.b) < 2 * fit.StdError("b");
      }
      ++curve_index;
    }
    // Four binomial standard deviations plus 1.5 % for the curvature of the model (the
    // coverage of a nonlinear fit is only asymptotically that of the linearised one).
    const double tol = 4 * std::sqrt(c.expected * (1 - c.expected) / trials) + 0.015;
    const double cov_a = static_cast<double>(covered_a) / trials;
    const double cov_b = static_cast<double>(covered_b) / trials;
    EXPECT_NEAR(cov_a, c.expected, tol) << c.what;
    EXPECT_NEAR(cov_b, c.expected, tol) << c.what;
    std::printf("coverage of +-2 se, %s: a %.3f, b %.3f (expected %.3f +- %.3f, %d fits)\n", c.what,
                cov_a, cov_b, c.expected, tol, trials);
  }
}

// The same for the straight line, whose coverage is exactly Student's t for Gaussian noise.
TEST(CurveFit, LinearStandardErrorsAreHonest) {
  const std::vector<double> speeds = {0.4, 0.6, 0.8, 1.0, 1.2, 1.4};
  constexpr int kSeeds = 1000;
  int covered_c0 = 0, covered_c1 = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    Rng rng = Rng::Stream(31, seed);
    CurveData d;
    for (double v : speeds) d.x.push_back(v), d.y.push_back(900 + 2500 * v + 60 * rng.Normal());
    CurveFit fit = FitLinear(d, "line");
    covered_c0 += std::abs(fit.Param("c0") - 900) < 2 * fit.StdError("c0");
    covered_c1 += std::abs(fit.Param("c1") - 2500) < 2 * fit.StdError("c1");
  }
  const double expected = fit_testing::StudentCoverage(2, 4);
  const double tol = 4 * std::sqrt(expected * (1 - expected) / kSeeds);
  const double cov_c0 = static_cast<double>(covered_c0) / kSeeds;
  const double cov_c1 = static_cast<double>(covered_c1) / kSeeds;
  EXPECT_NEAR(cov_c0, expected, tol);
  EXPECT_NEAR(cov_c1, expected, tol);
  std::printf(
      "coverage of +-2 se, straight line: c0 %.3f, c1 %.3f (expected %.3f +- %.3f, %d fits)\n",
      cov_c0, cov_c1, expected, tol, kSeeds);
}

TEST(CurveFit, LinearFitMatchesTheClosedFormAndItsStandardErrors) {
  // Fn0 at h = 60 mm against speed, from a straight line with noise.
  Rng rng(5);
  CurveData d;
  d.x_name = "speed_mps";
  d.y_name = "Fn0_N";
  for (double v : {0.4, 0.6, 0.8, 1.0, 1.2, 1.4}) {
    d.x.push_back(v);
    d.y.push_back(900 + 2500 * v + 40 * rng.Normal());
  }
  CurveFit fit = FitLinear(d, "Fn0(v) at h = 60 mm");
  const double n = 6;
  double mx = 0, my = 0;
  for (int i = 0; i < 6; ++i) mx += d.x[i] / n, my += d.y[i] / n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < 6; ++i) sxx += std::pow(d.x[i] - mx, 2), sxy += (d.x[i] - mx) * (d.y[i] - my);
  const double c1 = sxy / sxx, c0 = my - c1 * mx;
  double ssr = 0;
  for (int i = 0; i < 6; ++i) ssr += std::pow(d.y[i] - c0 - c1 * d.x[i], 2);
  const double s2 = ssr / (n - 2);
  EXPECT_NEAR(fit.Param("c0"), c0, 1e-8 * std::abs(c0));
  EXPECT_NEAR(fit.Param("c1"), c1, 1e-8 * std::abs(c1));
  EXPECT_NEAR(fit.StdError("c1"), std::sqrt(s2 / sxx), 1e-6 * std::sqrt(s2 / sxx));
  EXPECT_NEAR(fit.StdError("c0"), std::sqrt(s2 * (1 / n + mx * mx / sxx)),
              1e-6 * fit.StdError("c0"));
  EXPECT_NEAR(fit.covariance(0, 1), -s2 * mx / sxx, 1e-6 * s2 * mx / sxx);
  EXPECT_NEAR(fit.ssr, ssr, 1e-8 * ssr);
  EXPECT_LT(std::abs(fit.Param("c1") - 2500), 3 * fit.StdError("c1"));
}

TEST(CurveFit, LinearFitThroughThePapersSpeeds) {
  // The paper's Fn0 at three speeds and one depth lie close to a line (paper Fig. 7b).
  const auto paper = ResponseSurface::Paper();
  for (double h : {20.0, 40.0, 60.0, 80.0, 100.0, 120.0}) {
    CurveData d;
    for (double v : {0.6, 1.0, 1.4}) d.x.push_back(v), d.y.push_back(paper.Fn0_N(h, v));
    CurveFit fit = FitLinear(d, "Fn0(v)");
    EXPECT_GT(fit.Param("c1"), 0) << h;
    EXPECT_GT(fit.r_squared, 0.98) << h;
    EXPECT_EQ(fit.dof, 1);
  }
}

// Eliminating h from Fn0 = a1 (e^(b1 h) - 1) and SC = a2 (e^(b2 h) - 1) gives exactly
// SC = A ((1 + Fn0 / B)^C - 1) with A = a2, B = a1, C = b2 / b1.
TEST(CurveFit, PowerFormRecoversTheEliminatedPaperRelation) {
  const auto paper = ResponseSurface::Paper();
  for (std::size_t s = 0; s < 3; ++s) {
    const auto& f = paper.Fn0Curves()[s];
    const auto& c = paper.SCCurves()[s];
    CurveData exact;
    exact.x_name = "Fn0_N";
    exact.y_name = "SC_kPa";
    for (double h : Depths(10)) exact.x.push_back(f(h)), exact.y.push_back(c(h));
    CurveFit fit = FitPower(exact, "SC(Fn0)");
    EXPECT_NEAR(fit.Param("A"), c.a, 1e-6 * std::abs(c.a));
    EXPECT_NEAR(fit.Param("B"), f.a, 1e-6 * f.a);
    EXPECT_NEAR(fit.Param("C"), c.b / f.b, 1e-6 * std::abs(c.b / f.b));

    // With 2 % noise on both Fn0 and SC at 25 depths: within 3 se, and the relation itself
    // within 3 % of the true one over the sampled range.
    Rng rng = Rng::Stream(77, s);
    CurveData noisy = exact;
    noisy.x.clear();
    noisy.y.clear();
    for (double h : Depths(5)) {
      noisy.x.push_back(f(h) * (1 + 0.02 * rng.Normal()));
      noisy.y.push_back(c(h) * (1 + 0.02 * rng.Normal()));
    }
    CurveFit nf = FitPower(noisy, "SC(Fn0) noisy");
    EXPECT_LT(std::abs(nf.Param("A") - c.a), 3 * nf.StdError("A"));
    EXPECT_LT(std::abs(nf.Param("B") - f.a), 3 * nf.StdError("B"));
    EXPECT_LT(std::abs(nf.Param("C") - c.b / f.b), 3 * nf.StdError("C"));
    for (double h : Depths(10)) {
      if (h < 10) continue;
      EXPECT_NEAR(nf(f(h)), c(h), 0.03 * std::abs(c(h))) << "h = " << h;
    }
    // Monotone with a decreasing slope, as the sign constraints promise.
    double prev = nf(0), prev_slope = INFINITY;
    for (double x = 100; x <= 9000; x += 100) {
      const double slope = (nf(x) - prev) / 100;
      EXPECT_GT(slope, 0);
      EXPECT_LT(slope, prev_slope);
      prev = nf(x), prev_slope = slope;
    }
  }
}

TEST(CurveFit, WeightingModesAreConsistent) {
  const auto c = PaperCurves()[3].curve;  // SC at 0.6 m/s
  Rng rng(11);
  CurveData d = Sample(c, Depths(10), 0.02, rng, "SC_kPa", true);
  FitOptions abs_opt, rel_opt;
  rel_opt.sigma_mode = SigmaMode::kRelative;
  CurveFit a = FitExponential(d, ExponentialSign::kNegative, "abs", abs_opt);
  CurveFit r = FitExponential(d, ExponentialSign::kNegative, "rel", rel_opt);
  EXPECT_EQ(a.weighting, Weighting::kSigmaAbsolute);
  EXPECT_EQ(r.weighting, Weighting::kSigmaRelative);
  EXPECT_DOUBLE_EQ(a.Param("a"), r.Param("a"));
  const double red_chi2 = a.chi2 / a.dof;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(r.covariance(i, j), red_chi2 * a.covariance(i, j),
                  1e-6 * std::abs(red_chi2 * a.covariance(i, j)));
    }
  }
  // Equal sigmas are the unweighted fit, and relative sigmas then give its standard errors.
  CurveData equal = d;
  for (double& s : equal.sigma) s = 3.0;
  CurveData none = d;
  none.sigma.clear();
  CurveFit e = FitExponential(equal, ExponentialSign::kNegative, "equal", rel_opt);
  CurveFit u = FitExponential(none, ExponentialSign::kNegative, "none");
  EXPECT_NEAR(e.Param("b"), u.Param("b"), 1e-8 * std::abs(u.Param("b")));
  EXPECT_NEAR(e.StdError("a"), u.StdError("a"), 1e-6 * u.StdError("a"));
  EXPECT_NEAR(u.residual_std, std::sqrt(u.ssr / u.dof), 1e-12 * u.residual_std);
  // The proportional error model estimates the 2 % scatter.
  FitOptions prop;
  prop.error_model = ErrorModel::kProportional;
  CurveFit p = FitExponential(none, ExponentialSign::kNegative, "prop", prop);
  EXPECT_EQ(p.n_points, 12);  // h = 0 is left out
  EXPECT_TRUE(p.data.sigma.empty());
  EXPECT_GT(p.residual_std, 0.01);
  EXPECT_LT(p.residual_std, 0.04);
}

TEST(CurveFit, ResultsScaleWithTheUnits) {
  // Depth in metres instead of millimetres: b scales by 1000, a and all relative errors stay.
  const auto c = PaperCurves()[1].curve;
  Rng rng(3);
  CurveData mm = Sample(c, Depths(10), 0.02, rng, "Fn0_N");
  CurveData m = mm;
  for (double& x : m.x) x /= 1000;
  CurveFit f_mm = FitExponential(mm, ExponentialSign::kPositive, "mm");
  CurveFit f_m = FitExponential(m, ExponentialSign::kPositive, "m");
  EXPECT_NEAR(f_m.Param("a"), f_mm.Param("a"), 1e-7 * f_mm.Param("a"));
  EXPECT_NEAR(f_m.Param("b"), 1000 * f_mm.Param("b"), 1e-7 * 1000 * f_mm.Param("b"));
  EXPECT_NEAR(f_m.StdError("b") / f_m.Param("b"), f_mm.StdError("b") / f_mm.Param("b"), 1e-6);
}

TEST(CurveFit, TooFewPointsAreRefused) {
  CurveData d;
  d.x_name = "depth_mm";
  d.y_name = "Fn0_N";
  d.x = {20, 40};
  d.y = {800, 1700};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "Fn0(h) at v = 1 m/s"),
               "Fn0(h) at v = 1 m/s: too few points: 2 points, needs at least 3 (parameters + 1)");
  d.x = {0, 0, 20, 20};
  d.y = {0, 1, 800, 810};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "F"),
               "F: too few points: 1 distinct non-zero depth_mm value, needs at least 2");
  d.x = {0.5, 0.5, 0.5};
  d.y = {1, 2, 3};
  EXPECT_ERROR(FitLinear(d, "L"), "L: too few points: 1 distinct depth_mm value, needs at least 2");
  d.x = {100, 200, 300};
  EXPECT_ERROR(FitPower(d, "P"), "P: too few points: 3 points, needs at least 4");
  d.x = {0, 20, 40};
  d.y = {0, 800, 1700};
  FitOptions prop;
  prop.error_model = ErrorModel::kProportional;
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "F", prop),
               "F: too few points for the proportional error model (which leaves out the "
               "depth_mm = 0 points): 2 points, needs at least 3");
  EXPECT_EQ(TooFewPoints(CurveModel::kExponential, d), std::nullopt);
}

TEST(CurveFit, NonFiniteAndInconsistentInputIsRefused) {
  CurveData d;
  d.x_name = "depth_mm";
  d.y_name = "Fn0_N";
  d.x = {20, 40, 60, 80};
  d.y = {800, NAN, 3000, 4500};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "F"),
               "F: Fn0_N = nan at point 1 (depth_mm = 40)");
  d.y = {800, 1700, 3000, 4500};
  d.x[2] = INFINITY;
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "F"), "F: depth_mm = inf at point 2");
  d.x[2] = 60;
  d.sigma = {1, 1, 0, 1};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "F"),
               "F: sigma of Fn0_N = 0 at point 2 (depth_mm = 60): must be a finite number > 0");
  d.sigma = {1, 1};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "F"),
               "F: 4 points but 2 sigma values");
  d.sigma.clear();
  d.y.pop_back();
  EXPECT_ERROR(FitLinear(d, "F"), "F: 4 depth_mm values but 3 Fn0_N values");
}

TEST(CurveFit, DataThatCannotFollowTheFormAreRefused) {
  CurveData d;
  d.x_name = "depth_mm";
  d.y_name = "Fn0_N";
  d.x = {0, 20, 40, 60, 80, 100, 120};
  // Fn0 falling with depth.
  d.y = {5000, 4200, 3500, 2700, 2100, 1500, 900};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "Fn0(h) at v = 0.6 m/s"),
               "Fn0(h) at v = 0.6 m/s: Fn0_N does not increase with depth_mm (least-squares slope "
               "-34");
  // Fn0 rising but levelling off (concave): no convex exponential fits.
  d.y = {0, 1000, 1800, 2400, 2800, 3000, 3100};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kPositive, "F"),
               "F: Fn0_N does not grow faster than linearly with depth_mm (the best rate b tends "
               "to 0)");
  // SC rising ever faster (convex): no saturating exponential fits.
  d.y_name = "SC_kPa";
  d.y = {0, 20, 50, 100, 180, 300, 480};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kNegative, "SC"),
               "SC: SC_kPa does not level off with depth_mm");
  // SC already saturated at the first depth: b is not determined.
  d.y = {0, 500, 500.1, 499.9, 500, 500.2, 499.8};
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kNegative, "SC"),
               "the data saturate before the smallest non-zero depth_mm, so b is not determined");
  // All SC equal.
  d.y.assign(7, 300);
  EXPECT_ERROR(FitExponential(d, ExponentialSign::kNegative, "SC"),
               "SC: all SC_kPa values are equal (300): there is no trend to fit");
  // SC(Fn0): falling, and a straight line (no curvature to determine B and C).
  d.x_name = "Fn0_N";
  d.x = {100, 500, 1000, 2000, 4000, 8000};
  d.y = {400, 380, 350, 300, 250, 200};
  EXPECT_ERROR(FitPower(d, "SC(Fn0)"), "SC(Fn0): SC_kPa does not increase with Fn0_N");
  d.y = {10, 50, 100, 200, 400, 800};
  EXPECT_ERROR(FitPower(d, "SC(Fn0)"),
               "SC(Fn0): the best fit lies at the edge of the search range");
}

TEST(CurveFit, SolverFailuresAreReported) {
  const auto paper = ResponseSurface::Paper();
  const auto& f = paper.Fn0Curves()[0];
  const auto& c = paper.SCCurves()[0];
  Rng rng(9);
  CurveData d;
  d.x_name = "Fn0_N";
  d.y_name = "SC_kPa";
  for (double h : Depths(20)) {
    d.x.push_back(f(h) * (1 + 0.02 * rng.Normal()));
    d.y.push_back(c(h) * (1 + 0.02 * rng.Normal()));
  }
  FitOptions opt;
  opt.max_iterations = 2;
  EXPECT_ERROR(FitPower(d, "SC(Fn0)", opt),
               "SC(Fn0): the least-squares solve did not converge in 2 iterations");
  // x values that differ only in the 12th digit: a line through them is not determined.
  CurveData line;
  line.x_name = "speed_mps";
  line.y_name = "Fn0_N";
  line.x = {1.0, 1.0 + 1e-12, 1.0 + 2e-12};
  line.y = {1000, 1100, 1150};
  EXPECT_ERROR(FitLinear(line, "Fn0(v) at h = 40 mm"),
               "Fn0(v) at h = 40 mm: the covariance is singular");
}

TEST(CurveFit, NamesRoundTrip) {
  for (CurveModel m : {CurveModel::kExponential, CurveModel::kLinear, CurveModel::kPower}) {
    EXPECT_EQ(ModelFromName(ModelName(m)), m);
    EXPECT_EQ(static_cast<int>(ParamNames(m).size()), NumParams(m));
  }
  for (Weighting w : {Weighting::kConstant, Weighting::kProportional, Weighting::kSigmaAbsolute,
                      Weighting::kSigmaRelative}) {
    EXPECT_EQ(WeightingFromName(WeightingName(w)), w);
  }
  EXPECT_ERROR(ModelFromName("cubic"), "unknown curve model 'cubic'");
  EXPECT_ERROR(ErrorModelFromName("poisson"), "unknown error model 'poisson'");
  EXPECT_ERROR(SigmaModeFromName("both"), "unknown sigma mode 'both'");
  EXPECT_EQ(Formula(CurveModel::kExponential, "depth_mm", "Fn0_N"),
            "Fn0_N = a * (exp(b * depth_mm) - 1)");
  EXPECT_ERROR(CurveFit{}.Param("z"), "linear curve has no parameter 'z'");
}

}  // namespace
}  // namespace seedbed::calibration
