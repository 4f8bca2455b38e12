// Synthetic data from the paper's fitted curves (SPEC section 4), for the fit tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "calibration/fit/curve_fit.h"
#include "calibration/fit/response_surface.h"
#include "seedbed/core/rng.h"

namespace seedbed::calibration::fit_testing {

// Depths 0, step, ..., 120 mm.
inline std::vector<double> Depths(double step_mm) {
  std::vector<double> h;
  for (double x = 0; x <= 120 + 1e-9; x += step_mm) h.push_back(x);
  return h;
}

// y = curve(h) (1 + rel_noise N(0, 1)); with `with_sigma`, sigma = rel_noise |curve(h)| (the
// true scatter), and points where it is 0 are left out.
inline CurveData Sample(const ExponentialCurve& curve, const std::vector<double>& depths,
                        double rel_noise, Rng& rng, const char* y_name, bool with_sigma = false) {
  CurveData d;
  d.x_name = "depth_mm";
  d.y_name = y_name;
  for (double h : depths) {
    const double y = curve(h);
    if (with_sigma && y == 0) continue;
    d.x.push_back(h);
    d.y.push_back(y * (1 + rel_noise * rng.Normal()));
    if (with_sigma) d.sigma.push_back(rel_noise * std::abs(y));
  }
  return d;
}

// P(|T| < k) for Student's t with `dof` degrees of freedom (Simpson's rule on the density).
inline double StudentCoverage(double k, int dof) {
  const double nu = dof;
  const double c =
      std::exp(std::lgamma((nu + 1) / 2) - std::lgamma(nu / 2)) / std::sqrt(nu * std::numbers::pi);
  const int n = 4000;
  const double dt = k / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    const double f = c * std::pow(1 + t * t / nu, -(nu + 1) / 2);
    sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return 2 * sum * dt / 3;
}

// P(|Z| < k) for the standard normal.
inline double NormalCoverage(double k) { return std::erf(k / std::sqrt(2.0)); }

}  // namespace seedbed::calibration::fit_testing
