#include "calibration/calibrate/least_squares.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "seedbed/core/error.h"

namespace seedbed::calibration {

namespace {

class SurrogateResiduals final : public ceres::CostFunction {
 public:
  explicit SurrogateResiduals(const LeastSquaresProblem& p) : p_(p) {
    set_num_residuals(static_cast<int>(p.models.size()));
    mutable_parameter_block_sizes()->push_back(p.models.front()->Dims());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int d = p_.models.front()->Dims();
    const Eigen::Map<const Eigen::VectorXd> u(parameters[0], d);
    Eigen::VectorXd g(d);
    for (std::size_t k = 0; k < p_.models.size(); ++k) {
      const bool want = jacobians && jacobians[0];
      const double m = p_.models[k]->Value(u, want ? &g : nullptr);
      residuals[k] = (m - p_.target(k)) / p_.sigma(k);
      if (!std::isfinite(residuals[k])) return false;
      if (want) {
        for (int j = 0; j < d; ++j) jacobians[0][k * d + j] = g(j) / p_.sigma(k);
      }
    }
    return true;
  }

 private:
  const LeastSquaresProblem& p_;
};

void CheckProblem(const LeastSquaresProblem& problem) {
  const std::size_t n = problem.models.size();
  if (n == 0) Fail("least squares: no observations");
  const int d = problem.models.front()->Dims();
  for (const auto* m : problem.models) {
    if (m->Dims() != d) Fail("least squares: models of different dimensions");
  }
  if (problem.target.size() != static_cast<Eigen::Index>(n) ||
      problem.sigma.size() != static_cast<Eigen::Index>(n)) {
    Fail("least squares: ", n, " models but ", problem.target.size(), " targets and ",
         problem.sigma.size(), " sigmas");
  }
  if (!(problem.sigma.array() > 0).all() || !problem.sigma.allFinite()) {
    Fail("least squares: every sigma must be finite and > 0");
  }
}

Eigen::VectorXd Lower(const LeastSquaresProblem& p, int d) {
  return p.lower.size() ? p.lower : Eigen::VectorXd::Zero(d);
}
Eigen::VectorXd Upper(const LeastSquaresProblem& p, int d) {
  return p.upper.size() ? p.upper : Eigen::VectorXd::Ones(d);
}

}  // namespace

LeastSquaresFit EvaluateLeastSquares(const LeastSquaresProblem& problem, const Eigen::VectorXd& u) {
  CheckProblem(problem);
  const std::size_t n = problem.models.size();
  const int d = problem.models.front()->Dims();
  if (u.size() != d) Fail("least squares: u has ", u.size(), " values, expected ", d);
  const Eigen::VectorXd lower = Lower(problem, d), upper = Upper(problem, d);
  LeastSquaresFit fit;
  fit.u = u;
  fit.predicted.resize(n);
  fit.residuals.resize(n);
  fit.jacobian.resize(n, d);
  Eigen::VectorXd g(d);
  for (std::size_t k = 0; k < n; ++k) {
    fit.predicted(k) = problem.models[k]->Value(u, &g);
    fit.residuals(k) = (fit.predicted(k) - problem.target(k)) / problem.sigma(k);
    fit.jacobian.row(k) = g.transpose();
  }
  fit.chi2 = fit.residuals.squaredNorm();
  const Eigen::MatrixXd jw = problem.sigma.cwiseInverse().asDiagonal() * fit.jacobian;
  fit.fisher = jw.transpose() * jw;
  fit.at_bound.resize(d);
  for (int j = 0; j < d; ++j) {
    fit.at_bound[j] = u(j) - lower(j) < 1e-6 || upper(j) - u(j) < 1e-6;
  }
  // Covariance with ceres::Covariance on the problem at u.
  Eigen::VectorXd x = u;
  ceres::Problem cp;
  cp.AddResidualBlock(new SurrogateResiduals(problem), nullptr, x.data());
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks{{x.data(), x.data()}};
  if (covariance.Compute(blocks, &cp)) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(d, d);
    covariance.GetCovarianceBlock(x.data(), x.data(), c.data());
    fit.covariance = c;
  } else {
    fit.covariance_message =
        "the Fisher matrix J'WJ is singular: some combination of the parameters does not change "
        "the observations at all (see the directions above)";
  }
  return fit;
}

LeastSquaresFit MinimiseLeastSquares(const LeastSquaresProblem& problem,
                                     const std::vector<Eigen::VectorXd>& starts) {
  CheckProblem(problem);
  const int d = problem.models.front()->Dims();
  const Eigen::VectorXd lower = Lower(problem, d), upper = Upper(problem, d);
  if (starts.empty()) Fail("least squares: no start");

  LeastSquaresFit best;
  best.chi2 = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < starts.size(); ++s) {
    if (starts[s].size() != d || ((starts[s] - lower).array() < -1e-12).any() ||
        ((upper - starts[s]).array() < -1e-12).any()) {
      Fail("least squares: start ", s, " is outside the bounds");
    }
    Eigen::VectorXd u = starts[s].cwiseMax(lower).cwiseMin(upper);
    ceres::Problem cp;
    cp.AddResidualBlock(new SurrogateResiduals(problem), nullptr, u.data());
    for (int j = 0; j < d; ++j) {
      cp.SetParameterLowerBound(u.data(), j, lower(j));
      cp.SetParameterUpperBound(u.data(), j, upper(j));
    }
    ceres::Solver::Options o;
    o.linear_solver_type = ceres::DENSE_QR;
    o.max_num_iterations = 200;
    o.function_tolerance = 1e-12;
    o.gradient_tolerance = 1e-12;
    o.parameter_tolerance = 1e-12;
    o.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(o, &cp, &summary);
    const double chi2 = 2 * summary.final_cost;
    if (!summary.IsSolutionUsable() || !(chi2 < best.chi2)) continue;
    best.u = u;
    best.chi2 = chi2;
    best.converged = summary.termination_type == ceres::CONVERGENCE;
    best.iterations = static_cast<int>(summary.iterations.size());
    best.start = static_cast<int>(s);
  }
  if (best.u.size() == 0) Fail("least squares: no start gave a usable solution");
  LeastSquaresFit out = EvaluateLeastSquares(problem, best.u);
  out.converged = best.converged;
  out.iterations = best.iterations;
  out.start = best.start;
  return out;
}

}  // namespace seedbed::calibration
