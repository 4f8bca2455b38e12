#include "calibration/fit/response_surface.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/error.h"

namespace seedbed::calibration {

double ExponentialCurve::operator()(double depth_mm) const { return a * std::expm1(b * depth_mm); }

namespace {
void CheckCurves(std::vector<ExponentialCurve>& curves, const char* what) {
  if (curves.empty()) Fail("response surface: no ", what, " curves");
  std::sort(curves.begin(), curves.end(),
            [](const auto& x, const auto& y) { return x.speed_mps < y.speed_mps; });
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    if (!std::isfinite(c.a) || !std::isfinite(c.b) || !std::isfinite(c.speed_mps)) {
      Fail("response surface: ", what, " curve at v = ", c.speed_mps, " has non-finite values");
    }
    if (i > 0 && c.speed_mps == curves[i - 1].speed_mps) {
      Fail("response surface: two ", what, " curves at the same speed ", c.speed_mps, " m/s");
    }
  }
}
}  // namespace

ResponseSurface::ResponseSurface(std::vector<ExponentialCurve> fn0,
                                 std::vector<ExponentialCurve> sc)
    : fn0_(std::move(fn0)), sc_(std::move(sc)) {
  CheckCurves(fn0_, "Fn0");
  CheckCurves(sc_, "SC");
}

ResponseSurface ResponseSurface::Paper() {
  return ResponseSurface(
      {{0.6, 4000, 0.009026}, {1.0, 6025, 0.007269}, {1.4, 8260, 0.006015}},
      {{0.6, -550.3, -0.03747}, {1.0, -517.8, -0.03762}, {1.4, -497.5, -0.03783}});
}

double ResponseSurface::Evaluate(const std::vector<ExponentialCurve>& curves, double depth_mm,
                                 double speed_mps) {
  if (depth_mm <= 0) return 0.0;
  if (curves.size() == 1) return curves[0](depth_mm);
  std::size_t hi = 1;
  while (hi + 1 < curves.size() && curves[hi].speed_mps < speed_mps) ++hi;
  const auto& c0 = curves[hi - 1];
  const auto& c1 = curves[hi];
  double t = (speed_mps - c0.speed_mps) / (c1.speed_mps - c0.speed_mps);
  return (1 - t) * c0(depth_mm) + t * c1(depth_mm);
}

double ResponseSurface::Fn0_N(double depth_mm, double speed_mps) const {
  return Evaluate(fn0_, depth_mm, speed_mps);
}

double ResponseSurface::SC_kPa(double depth_mm, double speed_mps) const {
  return Evaluate(sc_, depth_mm, speed_mps);
}

double ResponseSurface::DepthForForce_mm(double force_N, double speed_mps) const {
  if (force_N <= 0) return 0.0;
  double lo = 0, hi = 1;
  while (Fn0_N(hi, speed_mps) < force_N) {
    hi *= 2;
    if (hi > 1e5) Fail("response surface: no depth gives Fn0 = ", force_N, " N at v = ", speed_mps);
  }
  for (int i = 0; i < 80; ++i) {
    double mid = 0.5 * (lo + hi);
    (Fn0_N(mid, speed_mps) < force_N ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace seedbed::calibration
