// Least squares on surrogates with bounds and ceres::Covariance
// (calibration/calibrate/least_squares.h), on functions with a known optimum and covariance.
#include "calibration/calibrate/least_squares.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>
#include <memory>

#include "seedbed/core/error.h"

namespace seedbed::calibration {
namespace {

// m(u) = a'u + b, or any function with its gradient.
class FunctionModel final : public ObservationModel {
 public:
  using F = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)>;
  FunctionModel(int d, F f) : d_(d), f_(std::move(f)) {}
  int Dims() const override { return d_; }
  double Value(const Eigen::VectorXd& u, Eigen::VectorXd* g) const override { return f_(u, g); }

 private:
  int d_;
  F f_;
};

std::unique_ptr<FunctionModel> Linear(Eigen::VectorXd a, double b) {
  const int d = static_cast<int>(a.size());
  return std::make_unique<FunctionModel>(d, [a, b](const Eigen::VectorXd& u, Eigen::VectorXd* g) {
    if (g) *g = a;
    return a.dot(u) + b;
  });
}

TEST(LeastSquares, LinearModelsGiveTheKnownOptimumAndCovariance) {
  // Four observations of two parameters; the data are exact at u* = (0.3, 0.6).
  Eigen::MatrixXd a(4, 2);
  a << 2, 1, -1, 3, 0.5, 0.5, 4, -2;
  const Eigen::Vector2d truth(0.3, 0.6);
  std::vector<std::unique_ptr<FunctionModel>> models;
  LeastSquaresProblem p;
  p.target.resize(4);
  p.sigma.resize(4);
  for (int k = 0; k < 4; ++k) {
    models.push_back(Linear(a.row(k).transpose(), 0.1 * k));
    p.models.push_back(models.back().get());
    p.target(k) = a.row(k).dot(truth) + 0.1 * k;
    p.sigma(k) = 0.05 * (k + 1);
  }
  const LeastSquaresFit fit = MinimiseLeastSquares(p, {Eigen::Vector2d(0.9, 0.1)});
  EXPECT_NEAR(fit.u(0), 0.3, 1e-8);
  EXPECT_NEAR(fit.u(1), 0.6, 1e-8);
  EXPECT_NEAR(fit.chi2, 0, 1e-12);
  const Eigen::MatrixXd w = p.sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  const Eigen::MatrixXd expected = (a.transpose() * w * a).inverse();
  ASSERT_EQ(fit.covariance.rows(), 2);
  EXPECT_LT((fit.covariance - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.norm());
  EXPECT_LT((fit.fisher - a.transpose() * w * a).norm(), 1e-9);
  EXPECT_FALSE(fit.at_bound[0] || fit.at_bound[1]);
}

TEST(LeastSquares, NonlinearOptimumFromSeveralStarts) {
  // (u1 - u0^2) / 0.1 and (u0 - 0.7): minimum at u = (0.7, 0.49), a curved valley.
  LeastSquaresProblem p;
  auto valley =
      std::make_unique<FunctionModel>(2, [](const Eigen::VectorXd& u, Eigen::VectorXd* g) {
        if (g) *g = Eigen::Vector2d(-2 * u(0), 1);
        return u(1) - u(0) * u(0);
      });
  auto along = Linear(Eigen::Vector2d(1, 0), 0);
  p.models = {valley.get(), along.get()};
  p.target = Eigen::Vector2d(0, 0.7);
  p.sigma = Eigen::Vector2d(0.1, 1);
  const LeastSquaresFit fit = MinimiseLeastSquares(
      p, {Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0), Eigen::Vector2d(0.5, 0.5)});
  EXPECT_NEAR(fit.u(0), 0.7, 1e-6);
  EXPECT_NEAR(fit.u(1), 0.49, 1e-6);
  // Covariance of the linearised problem: J = [[-1.4, 1] / 0.1, [1, 0]].
  Eigen::Matrix2d j;
  j << -14, 10, 1, 0;
  const Eigen::Matrix2d expected = (j.transpose() * j).inverse();
  EXPECT_LT((fit.covariance - expected).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(LeastSquares, BoundsHoldAndAreFlagged) {
  LeastSquaresProblem p;
  auto m = Linear(Eigen::Vector2d(1, 1), 0);
  auto n = Linear(Eigen::Vector2d(1, -1), 0);
  p.models = {m.get(), n.get()};
  p.target = Eigen::Vector2d(2.5, 0);  // unconstrained optimum u = (1.25, 1.25)
  p.sigma = Eigen::Vector2d(1, 1);
  const LeastSquaresFit fit = MinimiseLeastSquares(p, {Eigen::Vector2d(0.5, 0.5)});
  EXPECT_NEAR(fit.u(0), 1, 1e-9);
  EXPECT_NEAR(fit.u(1), 1, 1e-9);
  EXPECT_TRUE(fit.at_bound[0] && fit.at_bound[1]);
  EXPECT_NEAR(fit.chi2, 0.25, 1e-9);
}

TEST(LeastSquares, AnUnconstrainedDirectionHasNoCovariance) {
  LeastSquaresProblem p;
  auto m = Linear(Eigen::Vector2d(1, 0), 0);
  auto n = Linear(Eigen::Vector2d(2, 0), 0);
  p.models = {m.get(), n.get()};
  p.target = Eigen::Vector2d(0.5, 1.0);
  p.sigma = Eigen::Vector2d(1, 1);
  const LeastSquaresFit fit = MinimiseLeastSquares(p, {Eigen::Vector2d(0.5, 0.5)});
  EXPECT_NEAR(fit.u(0), 0.5, 1e-9);
  EXPECT_EQ(fit.covariance.size(), 0);
  EXPECT_FALSE(fit.covariance_message.empty());
}

TEST(LeastSquares, MalformedProblemsAreErrors) {
  LeastSquaresProblem p;
  auto m = Linear(Eigen::Vector2d(1, 0), 0);
  p.models = {m.get()};
  p.target = Eigen::VectorXd::Ones(1);
  p.sigma = Eigen::VectorXd::Zero(1);
  EXPECT_THROW(MinimiseLeastSquares(p, {Eigen::Vector2d(0.5, 0.5)}), Error);
  p.sigma(0) = 1;
  EXPECT_THROW(MinimiseLeastSquares(p, {}), Error);
  EXPECT_THROW(MinimiseLeastSquares(p, {Eigen::Vector2d(1.5, 0.5)}), Error);
}

}  // namespace
}  // namespace seedbed::calibration
