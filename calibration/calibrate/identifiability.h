// Uncertainty of calibrated parameters and what the data pin down, in plain language.
//
// From the covariance of the unit coordinates u at the optimum (least_squares.h) and the map
// u -> theta (parameters.h): the covariance of the physical parameters by the delta method,
// C_theta = D C_u D with D = diag(d theta / d u), standard errors and correlations. From the
// Fisher matrix F = J' W J: its eigen-decomposition in relative (logarithmic) coordinates
// z = ln theta, F_z = D_z^-1 F_u D_z^-1 with D_z = diag(d ln theta / d u), whose eigenvectors are
// the combinations of relative parameter changes the data constrain best (large eigenvalue) and
// worst (small eigenvalue); the standard deviation along eigenvector k is 1 / sqrt(lambda_k) in
// ln units (0.1 = about 10 %). Parameters whose value is 0 at the optimum use the unit coordinate
// instead of the logarithm.
//
// Verdicts, from sigma_u (the standard deviation in units of the bounds' width):
//   sigma_u < 0.05        pinned down (+-2 sigma covers under a fifth of the range)
//   0.05 <= sigma_u < 0.25  loosely determined
//   sigma_u >= 0.25       not determined by these data (+-2 sigma spans the range)
// and pairs with |correlation| >= 0.7 trade off (>= 0.9: strongly).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calibration/calibrate/parameters.h"

namespace seedbed::calibration {

struct Identifiability {
  Eigen::VectorXd theta;       // at the optimum
  Eigen::MatrixXd covariance;  // physical units; empty when C_u is
  Eigen::VectorXd std;         // sqrt(diag); nan when unavailable
  Eigen::VectorXd std_unit;    // sigma_u
  Eigen::MatrixXd correlation;
  Eigen::VectorXd fisher_eigenvalues;   // ascending, in relative coordinates
  Eigen::MatrixXd fisher_eigenvectors;  // columns, same order
  std::vector<bool> relative;           // per parameter: ln theta (true) or u (false)
  std::vector<std::string> verdict;     // per parameter
  std::string report;                   // plain-language text, several lines
};

// `cov_u` may be empty (singular Fisher matrix); `at_bound` flags parameters on a bound.
Identifiability AnalyseIdentifiability(const std::vector<FreeParameter>& params,
                                       const Eigen::VectorXd& u, const Eigen::MatrixXd& cov_u,
                                       const Eigen::MatrixXd& fisher_u,
                                       const std::vector<bool>& at_bound);

}  // namespace seedbed::calibration
