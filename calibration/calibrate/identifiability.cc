#include "calibration/calibrate/identifiability.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "seedbed/core/error.h"

namespace seedbed::calibration {

namespace {

std::string Fmt(double v, int digits = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string Percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100 * v);
  return buf;
}

}  // namespace

Identifiability AnalyseIdentifiability(const std::vector<FreeParameter>& params,
                                       const Eigen::VectorXd& u, const Eigen::MatrixXd& cov_u,
                                       const Eigen::MatrixXd& fisher_u,
                                       const std::vector<bool>& at_bound) {
  const Eigen::Index p = u.size();
  Identifiability r;
  r.theta = ToPhysical(params, u);
  Eigen::VectorXd dtheta(p), dz(p);
  r.relative.resize(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    dtheta(i) = params[i].Derivative(u(i));
    r.relative[i] = r.theta(i) > 0;
    dz(i) = r.relative[i] ? dtheta(i) / r.theta(i) : 1.0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.std = Eigen::VectorXd::Constant(p, nan);
  r.std_unit = Eigen::VectorXd::Constant(p, nan);
  if (cov_u.size() == p * p) {
    r.covariance = dtheta.asDiagonal() * cov_u * dtheta.asDiagonal();
    r.std = r.covariance.diagonal().cwiseMax(0).cwiseSqrt();
    r.std_unit = cov_u.diagonal().cwiseMax(0).cwiseSqrt();
    r.correlation.resize(p, p);
    for (Eigen::Index i = 0; i < p; ++i) {
      for (Eigen::Index j = 0; j < p; ++j) {
        const double s = r.std_unit(i) * r.std_unit(j);
        r.correlation(i, j) = s > 0 ? cov_u(i, j) / s : (i == j ? 1.0 : 0.0);
      }
    }
  }
  const Eigen::MatrixXd fz =
      dz.cwiseInverse().asDiagonal() * fisher_u * dz.cwiseInverse().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (fz + fz.transpose()));
  r.fisher_eigenvalues = eig.eigenvalues();
  r.fisher_eigenvectors = eig.eigenvectors();

  auto coord = [&](Eigen::Index i) {
    return r.relative[i] ? "ln " + params[i].name : "u(" + params[i].name + ")";
  };
  std::string text;
  text += "Parameters:\n";
  r.verdict.resize(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const auto& pa = params[i];
    std::string line =
        StrCat("  ", pa.name, " = ", Fmt(r.theta(i), 4), pa.unit.empty() ? "" : " " + pa.unit);
    if (std::isfinite(r.std(i))) {
      line += StrCat(" +- ", Fmt(r.std(i), 2),
                     r.theta(i) != 0 ? " (" + Percent(r.std(i) / std::abs(r.theta(i))) + ")" : "");
      const double su = r.std_unit(i);
      r.verdict[i] = su < 0.05   ? "pinned down"
                     : su < 0.25 ? "loosely determined"
                                 : "not determined by these data";
      line += StrCat(": ", r.verdict[i], " (1 sigma = ", Percent(su), " of the range ",
                     Fmt(pa.lower, 3), " .. ", Fmt(pa.upper, 3), ")");
    } else {
      r.verdict[i] = "not determined by these data";
      line += ": no covariance (the data do not constrain every direction); see below";
    }
    if (at_bound.size() == static_cast<std::size_t>(p) && at_bound[i]) {
      line += "; AT A BOUND: the data push it beyond the range, widen the bounds or fix it";
    }
    text += line + "\n";
  }
  if (r.correlation.size() > 0) {
    std::string pairs;
    for (Eigen::Index i = 0; i < p; ++i) {
      for (Eigen::Index j = i + 1; j < p; ++j) {
        const double c = r.correlation(i, j);
        if (std::abs(c) < 0.7) continue;
        pairs += StrCat(
            "  ", params[i].name, " and ", params[j].name, " trade off",
            std::abs(c) >= 0.9 ? " strongly" : "", " (correlation ", Fmt(c, 2), "): ",
            c < 0 ? "raising one and lowering the other" : "raising or lowering both together",
            " changes the observations little\n");
      }
    }
    text += pairs.empty() ? "No pair of parameters is strongly correlated (all |r| < 0.7).\n"
                          : "Trade-offs:\n" + pairs;
  }
  text += "Directions of the Fisher matrix in relative coordinates (worst determined first):\n";
  for (Eigen::Index k = 0; k < p; ++k) {
    const double lambda = r.fisher_eigenvalues(k);
    const Eigen::VectorXd v = r.fisher_eigenvectors.col(k);
    std::string combo;
    for (Eigen::Index i = 0; i < p; ++i) {
      if (std::abs(v(i)) < 0.2) continue;
      combo += StrCat(combo.empty() ? (v(i) < 0 ? "-" : "") : (v(i) < 0 ? " - " : " + "),
                      Fmt(std::abs(v(i)), 2), " ", coord(i));
    }
    const std::string sd =
        lambda > 0 ? StrCat("std ", Fmt(1 / std::sqrt(lambda), 2)) : std::string("unconstrained");
    text += StrCat("  ", combo, ": ", sd,
                   lambda > 0 && 1 / std::sqrt(lambda) > 0.3 ? " (poorly determined)" : "", "\n");
  }
  r.report = text;
  return r;
}

}  // namespace seedbed::calibration
