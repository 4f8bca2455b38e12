// Weighted least squares of observations modelled by smooth functions of the parameters (the
// surrogates), with bounds, by Ceres, and the covariance of the optimum by ceres::Covariance.
//
// Minimises chi2(u) = sum_k ((m_k(u) - y_k) / sigma_k)^2 over lower <= u <= upper
// (Levenberg-Marquardt, dense QR, analytic Jacobian from the models' gradients), from several
// starts, keeping the best. At the optimum the covariance of u is (J' W J)^-1, W = diag(1 /
// sigma^2), J = dm/du: the 1-sigma uncertainty when sigma is the 1-sigma uncertainty of y
// (absolute), to be multiplied by chi2 / (n - p) when sigma only sets relative weights. The
// Fisher matrix J' W J is returned as well; when it is singular (a parameter the data do not
// constrain at all) the covariance is not available and `covariance_message` says so.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calibration/calibrate/surrogate.h"

namespace seedbed::calibration {

struct LeastSquaresProblem {
  std::vector<const ObservationModel*> models;  // one per observation, all of the same Dims()
  Eigen::VectorXd target;                       // y
  Eigen::VectorXd sigma;                        // > 0
  Eigen::VectorXd lower, upper;                 // bounds of u (empty: the unit cube)
};

struct LeastSquaresFit {
  Eigen::VectorXd u;
  double chi2 = 0;
  Eigen::VectorXd predicted;   // m_k(u)
  Eigen::VectorXd residuals;   // (m_k(u) - y_k) / sigma_k
  Eigen::MatrixXd jacobian;    // dm/du, n x p, unweighted
  Eigen::MatrixXd fisher;      // J' W J
  Eigen::MatrixXd covariance;  // (J' W J)^-1 from ceres::Covariance; empty when singular
  std::string covariance_message;
  std::vector<bool> at_bound;  // per parameter, within 1e-6 of a bound
  bool converged = false;
  int iterations = 0;
  int start = 0;  // index of the start that won
};

// Error if the problem is malformed (sizes, sigma <= 0, no start, a start outside the bounds).
LeastSquaresFit MinimiseLeastSquares(const LeastSquaresProblem& problem,
                                     const std::vector<Eigen::VectorXd>& starts);

// Everything but the minimisation: chi2, predictions, Jacobian, Fisher matrix and covariance at
// a given u (the uncertainty of an optimum found earlier, with refitted models).
LeastSquaresFit EvaluateLeastSquares(const LeastSquaresProblem& problem, const Eigen::VectorXd& u);

}  // namespace seedbed::calibration
