#include "calibration/calibrate/lhs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "seedbed/core/error.h"
#include "seedbed/core/rng.h"

namespace seedbed::calibration {

namespace {

// Terms of phi_p^p: sum over pairs of (d / scale)^-p, with `scale` (the stratum width) fixed for
// the whole search so that sums compare (and the powers stay within double range).
class PhiP {
 public:
  PhiP(int n, const Eigen::MatrixXd& existing, double p)
      : existing_(existing), p_(p), n_(n), scale_(1.0 / n) {}

  double Pair(double d2) const {
    const double d = std::sqrt(std::max(d2, 1e-300)) / scale_;
    return std::pow(d, -p_);
  }

  // Contribution of point i against all others (the design's own rows and the existing ones).
  double PointTerm(const Eigen::MatrixXd& x, int i, int skip = -1) const {
    double s = 0;
    for (int j = 0; j < n_; ++j) {
      if (j == i || j == skip) continue;
      s += Pair((x.row(i) - x.row(j)).squaredNorm());
    }
    for (Eigen::Index j = 0; j < existing_.rows(); ++j) {
      s += Pair((x.row(i) - existing_.row(j)).squaredNorm());
    }
    return s;
  }

 private:
  const Eigen::MatrixXd& existing_;
  double p_;
  int n_;
  double scale_;
};

}  // namespace

Eigen::MatrixXd LatinHypercube(int n, int d, const LhsOptions& options,
                               const Eigen::MatrixXd& existing) {
  if (n < 1) Fail("Latin hypercube: ", n, " points: need at least 1");
  if (d < 1) Fail("Latin hypercube: ", d, " dimensions: need at least 1");
  if (existing.size() > 0 && existing.cols() != d) {
    Fail("Latin hypercube: existing points have ", existing.cols(), " coordinates, expected ", d);
  }
  Rng rng(options.seed);
  Eigen::MatrixXd x(n, d);
  std::vector<int> perm(n);
  for (int c = 0; c < d; ++c) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.Index(i + 1)]);
    for (int i = 0; i < n; ++i) x(i, c) = (perm[i] + 0.5) / n;
  }
  if (n < 2) return x;  // a single point has its one stratum per coordinate
  PhiP phi(n, existing, options.p);
  // Threshold accepting (the enhanced stochastic evolutionary search of Jin, Chen and Sudjianto
  // 2005, simplified): a swap that makes phi_p worse by less than a threshold is kept too, so
  // that the search leaves the local optima where every single swap is worse (greedy exchanges
  // stall there, e.g. with existing points in a corner); the threshold falls geometrically to 0
  // and the best design seen is the result.
  auto total = [&] {
    double s = 0;
    for (int i = 0; i < n; ++i) s += phi.PointTerm(x, i);  // counts internal pairs twice
    double ext = 0;
    for (int i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < existing.rows(); ++j) {
        ext += phi.Pair((x.row(i) - existing.row(j)).squaredNorm());
      }
    }
    return 0.5 * (s - ext) + ext;
  };
  const double inv_p = 1 / options.p;
  double sum = total();
  Eigen::MatrixXd best = x;
  double best_phi = std::pow(sum, inv_p);
  const double t0 = 0.01 * best_phi;
  for (int t = 0; t < options.exchanges; ++t) {
    const int c = static_cast<int>(rng.Index(d));
    const int i = static_cast<int>(rng.Index(n));
    int j = static_cast<int>(rng.Index(n - 1));
    if (j >= i) ++j;
    // Only the terms of points i and j change.
    const double before = phi.PointTerm(x, i) + phi.PointTerm(x, j, i);
    std::swap(x(i, c), x(j, c));
    const double after = phi.PointTerm(x, i) + phi.PointTerm(x, j, i);
    const double phi_old = std::pow(sum, inv_p);
    const double phi_new = std::pow(std::max(sum + after - before, 0.0), inv_p);
    const double progress = static_cast<double>(t) / options.exchanges;
    const double threshold = t0 * std::pow(1e-3, progress) * (1 - progress);
    if (phi_new - phi_old <= threshold * rng.Uniform(0, 1)) {
      sum += after - before;
      if (t % 64 == 0) sum = total();  // no drift from the running sum
      const double now = std::pow(sum, inv_p);
      if (now < best_phi) best_phi = now, best = x;
    } else {
      std::swap(x(i, c), x(j, c));
    }
  }
  x = best;
  return x;
}

double MinDistance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) {
      best = std::min(best, (a.row(i) - a.row(j)).norm());
    }
    for (Eigen::Index j = 0; j < b.rows(); ++j) best = std::min(best, (a.row(i) - b.row(j)).norm());
  }
  return best;
}

bool IsLatinHypercube(const Eigen::MatrixXd& design) {
  const Eigen::Index n = design.rows();
  for (Eigen::Index c = 0; c < design.cols(); ++c) {
    std::vector<int> count(n, 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double v = design(i, c);
      if (!(v >= 0 && v <= 1)) return false;
      const Eigen::Index k = std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(v * n));
      if (++count[k] > 1) return false;
    }
  }
  return true;
}

}  // namespace seedbed::calibration
