#include "calibration/calibrate/interpolation.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/error.h"

namespace seedbed::calibration {

Pchip::Pchip(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
  const std::size_t n = x_.size();
  if (n < 2 || y_.size() != n) Fail("interpolation: need at least two points with values");
  for (std::size_t i = 1; i < n; ++i) {
    if (!(x_[i] > x_[i - 1])) Fail("interpolation: abscissae must increase strictly");
  }
  std::vector<double> h(n - 1), delta(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x_[i + 1] - x_[i];
    delta[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  d_.assign(n, 0.0);
  if (n == 2) {
    d_[0] = d_[1] = delta[0];
    return;
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] > 0) {
      // Weighted harmonic mean (Fritsch and Butland 1984), monotone and C1.
      const double w1 = 2 * h[i] + h[i - 1], w2 = h[i] + 2 * h[i - 1];
      d_[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
    }
  }
  // One-sided three-point end slopes, limited to keep monotonicity.
  auto end_slope = [](double h0, double h1, double d0, double d1) {
    double d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (d * d0 <= 0) {
      d = 0;
    } else if (d0 * d1 <= 0 && std::abs(d) > std::abs(3 * d0)) {
      d = 3 * d0;
    }
    return d;
  };
  d_[0] = end_slope(h[0], h[1], delta[0], delta[1]);
  d_[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
}

double Pchip::operator()(double x) const {
  const std::size_t n = x_.size();
  if (x <= x_[0]) return y_[0] + (x - x_[0]) * (y_[1] - y_[0]) / (x_[1] - x_[0]);
  if (x >= x_[n - 1]) {
    return y_[n - 1] + (x - x_[n - 1]) * (y_[n - 1] - y_[n - 2]) / (x_[n - 1] - x_[n - 2]);
  }
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1);
  const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h;
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
  const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
  return h00 * y_[i] + h10 * h * d_[i] + h01 * y_[i + 1] + h11 * h * d_[i + 1];
}

std::vector<double> IsotonicIncreasing(const std::vector<double>& y) {
  // Blocks of (mean, count), merged while a block's mean is below its predecessor's.
  std::vector<double> mean;
  std::vector<int> count;
  for (double v : y) {
    mean.push_back(v);
    count.push_back(1);
    while (mean.size() > 1 && mean[mean.size() - 2] > mean.back()) {
      const double m2 = mean.back();
      const int c2 = count.back();
      mean.pop_back();
      count.pop_back();
      mean.back() = (mean.back() * count.back() + m2 * c2) / (count.back() + c2);
      count.back() += c2;
    }
  }
  std::vector<double> out;
  for (std::size_t b = 0; b < mean.size(); ++b) out.insert(out.end(), count[b], mean[b]);
  return out;
}

SetpointDepth DepthForForce(const std::vector<double>& depths_mm, const std::vector<double>& fn0_N,
                            double force_N) {
  if (depths_mm.size() != fn0_N.size() || depths_mm.empty()) {
    Fail("set-point depth: need Fn0 at one or more depths");
  }
  std::vector<double> x{0.0}, y{0.0};
  const std::vector<double> mono = IsotonicIncreasing(fn0_N);
  for (std::size_t i = 0; i < depths_mm.size(); ++i) {
    x.push_back(depths_mm[i]);
    y.push_back(std::max(mono[i], 0.0));
  }
  const Pchip f(x, y);
  const double slope_end = (y.back() - y[y.size() - 2]) / (x.back() - x[x.size() - 2]);
  SetpointDepth out;
  if (force_N <= 0) return out;
  if (force_N > y.back()) {
    if (!(slope_end > 0)) {
      Fail("set-point depth: Fn0 does not grow with depth (", y.back(), " N at ", x.back(),
           " mm); the set point ", force_N, " N cannot be reached");
    }
    out.depth_mm = x.back() + (force_N - y.back()) / slope_end;
    out.extrapolated = true;
    return out;
  }
  double lo = 0, hi = x.back();
  for (int it = 0; it < 200 && hi - lo > 1e-9 * x.back(); ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < force_N ? lo : hi) = mid;
  }
  out.depth_mm = 0.5 * (lo + hi);
  return out;
}

}  // namespace seedbed::calibration
