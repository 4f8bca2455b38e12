// Covariance in physical units, correlations, Fisher directions and the plain-language report
// (calibration/calibrate/identifiability.h).
#include "calibration/calibrate/identifiability.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

namespace seedbed::calibration {
namespace {

std::vector<FreeParameter> Params() {
  return {
      {"friction", {"contact.pairs.0.friction"}, 0.1, 0.8, ParameterScale::kLinear, ""},
      {"rolling_friction",
       {"contact.pairs.0.rolling_friction"},
       0.02,
       0.4,
       ParameterScale::kLinear,
       ""},
      {"shear_modulus", {"materials.soil.shear_modulus"}, 1e5, 1e7, ParameterScale::kLog, "Pa"}};
}

TEST(Identifiability, PhysicalCovarianceVerdictsAndTradeOffs) {
  const auto params = Params();
  const Eigen::Vector3d u(0.5, 0.5, 0.5);
  // sigma_u = 0.02, 0.1, 0.4; friction and rolling friction correlated -0.95.
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const Eigen::Vector3d s(0.02, 0.1, 0.4);
  cov.diagonal() = s.cwiseAbs2();
  cov(0, 1) = cov(1, 0) = -0.95 * s(0) * s(1);
  const Eigen::Matrix3d fisher = cov.inverse();
  const Identifiability id = AnalyseIdentifiability(params, u, cov, fisher, {false, false, false});
  EXPECT_NEAR(id.theta(0), 0.45, 1e-12);
  EXPECT_NEAR(id.theta(2), 1e6, 1e-6);
  EXPECT_NEAR(id.std(0), 0.02 * 0.7, 1e-12);  // linear: width x sigma_u
  // log scale: d theta / d u = theta ln(upper / lower)
  EXPECT_NEAR(id.std(2), 0.4 * 1e6 * std::log(100.0), 1e-3);
  EXPECT_NEAR(id.correlation(0, 1), -0.95, 1e-12);
  EXPECT_EQ(id.verdict[0], "pinned down");
  EXPECT_EQ(id.verdict[1], "loosely determined");
  EXPECT_EQ(id.verdict[2], "not determined by these data");
  EXPECT_NE(id.report.find("friction and rolling_friction trade off strongly (correlation -0.95)"),
            std::string::npos)
      << id.report;
  EXPECT_NE(id.report.find("raising one and lowering the other"), std::string::npos);
  // Eigenvalues ascending; the weakest direction is dominated by the shear modulus.
  EXPECT_LE(id.fisher_eigenvalues(0), id.fisher_eigenvalues(1));
  EXPECT_GT(std::abs(id.fisher_eigenvectors(2, 0)), 0.9);
}

TEST(Identifiability, RelativeCoordinatesOfTheFisherMatrix) {
  // One parameter: F_z = F_u / (d ln theta / d u)^2, so 1 / sqrt(lambda) is the relative std.
  const std::vector<FreeParameter> p{{"g", {"a.g"}, 1, 4, ParameterScale::kLinear, ""}};
  Eigen::VectorXd u(1);
  u << 1.0 / 3.0;  // theta = 2
  Eigen::MatrixXd cov(1, 1), fisher(1, 1);
  cov << 0.01;  // sigma_u = 0.1 -> sigma_theta = 0.3, relative 0.15
  fisher << 100;
  const Identifiability id = AnalyseIdentifiability(p, u, cov, fisher, {true});
  EXPECT_NEAR(id.std(0), 0.3, 1e-12);
  EXPECT_NEAR(1 / std::sqrt(id.fisher_eigenvalues(0)), 0.15, 1e-12);
  EXPECT_NE(id.report.find("AT A BOUND"), std::string::npos);
}

TEST(Identifiability, WithoutCovarianceEveryParameterIsFlagged) {
  const auto params = Params();
  const Eigen::Vector3d u(0.2, 0.4, 0.6);
  Eigen::Matrix3d fisher = Eigen::Matrix3d::Zero();
  fisher(0, 0) = 1e4;
  const Identifiability id = AnalyseIdentifiability(params, u, Eigen::MatrixXd(), fisher, {});
  EXPECT_TRUE(std::isnan(id.std(0)));
  EXPECT_EQ(id.verdict[1], "not determined by these data");
  EXPECT_NE(id.report.find("unconstrained"), std::string::npos) << id.report;
}

}  // namespace
}  // namespace seedbed::calibration
