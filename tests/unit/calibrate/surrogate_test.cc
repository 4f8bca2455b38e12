// Surrogates of observations over the parameters (calibration/calibrate/surrogate.h): exact on
// polynomials, accurate on smooth functions, leave-one-out cross-validation against refits,
// noise estimates, gradients.
#include "calibration/calibrate/surrogate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "calibration/calibrate/lhs.h"
#include "seedbed/core/error.h"
#include "seedbed/core/rng.h"

namespace seedbed::calibration {
namespace {

using Fn = std::function<double(const Eigen::VectorXd&)>;

Eigen::VectorXd Sample(const Eigen::MatrixXd& x, const Fn& f, double noise = 0,
                       std::uint64_t seed = 9) {
  Rng rng(seed);
  Eigen::VectorXd y(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) y(i) = f(x.row(i).transpose()) + noise * rng.Normal();
  return y;
}

double Quadratic(const Eigen::VectorXd& u) {
  return 3 + 2 * u(0) - u(1) + 4 * u(0) * u(0) - 1.5 * u(0) * u(1) + 0.7 * u(1) * u(1) +
         0.3 * u(2) - 0.9 * u(2) * u(0);
}

void ExpectGradientMatches(const Surrogate& s, const Eigen::VectorXd& u, double tol) {
  Eigen::VectorXd g;
  s.Value(u, &g);
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    Eigen::VectorXd a = u, b = u;
    a(j) += 1e-6;
    b(j) -= 1e-6;
    const double fd = (s.Value(a) - s.Value(b)) / 2e-6;
    EXPECT_NEAR(g(j), fd, tol * (1 + std::abs(fd))) << "component " << j;
  }
}

TEST(QuadraticSurrogate, ExactOnAQuadraticWithZeroLooError) {
  const Eigen::MatrixXd x = LatinHypercube(16, 3, {.seed = 1});  // 10 coefficients
  const auto s = FitQuadratic(x, Sample(x, Quadratic), "quadratic");
  EXPECT_EQ(s->Kind(), SurrogateKind::kQuadratic);
  const Eigen::MatrixXd test = LatinHypercube(9, 3, {.seed = 5});
  for (Eigen::Index i = 0; i < test.rows(); ++i) {
    const Eigen::VectorXd u = test.row(i).transpose();
    EXPECT_NEAR(s->Value(u), Quadratic(u), 1e-6);
    ExpectGradientMatches(*s, u, 1e-5);
  }
  EXPECT_LT(s->Loo().rmse, 1e-6);
  EXPECT_GT(s->Loo().q2, 1 - 1e-9);
}

TEST(QuadraticSurrogate, LooResidualsEqualRefitsWithoutEachRun) {
  // The closed form e_i / (1 - H_ii) is exactly the residual of a refit without run i at the
  // same ridge. Refits that choose their own ridge by cross-validation may pick another one (the
  // data differ), so they agree only in total.
  const auto cubic = [](const Eigen::VectorXd& u) { return std::pow(u(0), 3) + u(1) * u(0); };
  const Eigen::MatrixXd x = LatinHypercube(14, 2, {.seed = 4});
  const Eigen::VectorXd y = Sample(x, cubic);
  const auto s = FitQuadratic(x, y, "cubic");
  double lambda = -1;
  for (const auto& [name, value] : s->Settings()) {
    if (name == "ridge") lambda = value(0);
  }
  ASSERT_GE(lambda, 0);
  double own_press = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Eigen::MatrixXd xi(x.rows() - 1, 2);
    Eigen::VectorXd yi(x.rows() - 1);
    for (Eigen::Index r = 0, k = 0; r < x.rows(); ++r) {
      if (r == i) continue;
      xi.row(k) = x.row(r);
      yi(k++) = y(r);
    }
    const auto refit = FitQuadratic(xi, yi, "refit", lambda);
    const double residual = y(i) - refit->Value(x.row(i).transpose());
    EXPECT_NEAR(s->Loo().residuals(i), residual, 1e-8 * (1 + std::abs(residual))) << i;
    const double own = y(i) - FitQuadratic(xi, yi, "own ridge")->Value(x.row(i).transpose());
    own_press += own * own;
  }
  const double own_rmse = std::sqrt(own_press / x.rows());
  EXPECT_NEAR(s->Loo().rmse, own_rmse, 0.5 * own_rmse);
}

TEST(QuadraticSurrogate, NoiseEstimateAndRidgeWithFewRuns) {
  const Eigen::MatrixXd x = LatinHypercube(60, 2, {.seed = 2});
  const auto s = FitQuadratic(x, Sample(x, Quadratic, 0.2), "noisy");
  EXPECT_NEAR(s->NoiseStd(), 0.2, 0.06);
  EXPECT_NEAR(s->Loo().rmse, 0.2, 0.08);
  // Fewer runs than coefficients: the ridge keeps it determined and the LOO error honest.
  const Eigen::MatrixXd few = LatinHypercube(6, 3, {.seed = 3});
  const auto r = FitQuadratic(few, Sample(few, Quadratic), "few");
  EXPECT_TRUE(std::isfinite(r->Loo().rmse));
  EXPECT_GT(r->Loo().rmse, 0);
}

TEST(GaussianProcessSurrogate, InterpolatesASmoothFunction) {
  const auto f = [](const Eigen::VectorXd& u) { return std::sin(3 * u(0)) + 2 * u(1) * u(1); };
  const Eigen::MatrixXd x = LatinHypercube(30, 2, {.seed = 6});
  const auto s = FitGaussianProcess(x, Sample(x, f), "smooth");
  EXPECT_EQ(s->Kind(), SurrogateKind::kGaussianProcess);
  const Eigen::MatrixXd test = LatinHypercube(20, 2, {.seed = 11});
  double worst = 0;
  for (Eigen::Index i = 0; i < test.rows(); ++i) {
    const Eigen::VectorXd u = test.row(i).transpose();
    worst = std::max(worst, std::abs(s->Value(u) - f(u)));
    ExpectGradientMatches(*s, u, 1e-4);
  }
  EXPECT_LT(worst, 0.02);  // the function spans about 3
  EXPECT_GT(s->Loo().q2, 0.99);
  EXPECT_LT(s->NoiseStd(), 0.01);
  // At a design point the posterior is nearly certain; far from the data it is not.
  EXPECT_LT(s->PredictiveStd(x.row(0).transpose()), 0.02);
}

TEST(GaussianProcessSurrogate, LooResidualsMatchTheirDefinition) {
  // y_i minus the mean of the process conditioned on the other runs (same hyperparameters):
  // with a nugget of ~0 on exact data, refits without run i (own hyperparameters) agree closely.
  const auto f = [](const Eigen::VectorXd& u) { return std::exp(u(0)) - u(1); };
  const Eigen::MatrixXd x = LatinHypercube(15, 2, {.seed = 8});
  const Eigen::VectorXd y = Sample(x, f);
  const auto s = FitGaussianProcess(x, y, "exp");
  double rms = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Eigen::MatrixXd xi(x.rows() - 1, 2);
    Eigen::VectorXd yi(x.rows() - 1);
    for (Eigen::Index r = 0, k = 0; r < x.rows(); ++r) {
      if (r == i) continue;
      xi.row(k) = x.row(r);
      yi(k++) = y(r);
    }
    const double residual = y(i) - FitGaussianProcess(xi, yi, "refit")->Value(x.row(i).transpose());
    rms += residual * residual / x.rows();
  }
  EXPECT_NEAR(s->Loo().rmse, std::sqrt(rms), 0.5 * std::sqrt(rms) + 1e-4);
}

TEST(GaussianProcessSurrogate, EstimatesTheNoise) {
  const auto f = [](const Eigen::VectorXd& u) { return 5 * u(0) + std::cos(4 * u(1)); };
  const Eigen::MatrixXd x = LatinHypercube(50, 2, {.seed = 12});
  const auto s = FitGaussianProcess(x, Sample(x, f, 0.1, 21), "noisy");
  EXPECT_GT(s->NoiseStd(), 0.05);
  EXPECT_LT(s->NoiseStd(), 0.18);
}

TEST(AutoSurrogate, KeepsTheBetterByCrossValidation) {
  const auto f = [](const Eigen::VectorXd& u) { return std::sin(6 * u(0)) * u(1); };
  const Eigen::MatrixXd x = LatinHypercube(25, 2, {.seed = 13});
  const Eigen::VectorXd y = Sample(x, f);
  const double q = FitQuadratic(x, y, "q")->Loo().rmse;
  const double g = FitGaussianProcess(x, y, "g")->Loo().rmse;
  const auto a = FitSurrogate(x, y, "auto");
  EXPECT_DOUBLE_EQ(a->Loo().rmse, std::min(q, g));
  EXPECT_EQ(a->Kind(), g < q ? SurrogateKind::kGaussianProcess : SurrogateKind::kQuadratic);
  EXPECT_EQ(SurrogateKindFromName("gp"), SurrogateKind::kGaussianProcess);
  EXPECT_THROW(SurrogateKindFromName("kriging"), Error);
}

TEST(Surrogates, BadDataAreErrors) {
  const Eigen::MatrixXd x = LatinHypercube(5, 2, {.seed = 1});
  EXPECT_THROW(FitQuadratic(x.topRows(2), Eigen::VectorXd::Ones(2), "two"), Error);
  EXPECT_THROW(FitGaussianProcess(x, Eigen::VectorXd::Ones(4), "sizes"), Error);
  Eigen::VectorXd y = Eigen::VectorXd::Ones(5);
  y(2) = std::nan("");
  EXPECT_THROW(FitSurrogate(x, y, "nan"), Error);
}

}  // namespace
}  // namespace seedbed::calibration
