// Fn0(h, v) and SC(h, v) as surfaces over compaction depth and forward speed, built from fitted
// curves of the paper's form y = a (exp(b h) - 1) at a few speeds (SPEC section 4). Used by the
// surrogate plant of the control experiments and by calibration against target curves.
//
// Between the fitted speeds the value (not the coefficients) is interpolated linearly in v, and
// beyond the end speeds it is extrapolated linearly from the two nearest curves (Fn0 is about
// linear in v over 0.4-1.4 m/s, paper Fig. 7b). Depths h <= 0 give 0 (the roller is not in the
// soil). Units: depth in mm, speed in m/s, Fn0 in N for the 1100 mm roller, SC in kPa.
#pragma once

#include <string>
#include <vector>

namespace seedbed::calibration {

// y(h) = a (exp(b h) - 1), h in mm.
struct ExponentialCurve {
  double speed_mps = 0;
  double a = 0;
  double b = 0;
  double operator()(double depth_mm) const;
};

class ResponseSurface {
 public:
  // `fn0` and `sc` each need at least one curve, with distinct speeds; throws seedbed::Error.
  ResponseSurface(std::vector<ExponentialCurve> fn0, std::vector<ExponentialCurve> sc);

  // The paper's curves: Fn0 at v = 0.6, 1.0, 1.4 m/s with a = 4000, 6025, 8260 and
  // b = 0.009026, 0.007269, 0.006015; SC with a = -550.3, -517.8, -497.5 and
  // b = -0.03747, -0.03762, -0.03783.
  static ResponseSurface Paper();
  // The per-speed Fn0(h) and SC(h) fits of a `seedbed fit` result file (fit.json, docs/fit.md);
  // Error if the file cannot be read, is not a fit file, or lacks either family.
  static ResponseSurface FromFitJson(const std::string& path);

  double Fn0_N(double depth_mm, double speed_mps) const;
  double SC_kPa(double depth_mm, double speed_mps) const;
  // The depth at which Fn0 equals `force_N` at this speed (bisection on the monotone surface);
  // 0 for force_N <= 0.
  double DepthForForce_mm(double force_N, double speed_mps) const;

  const std::vector<ExponentialCurve>& Fn0Curves() const { return fn0_; }
  const std::vector<ExponentialCurve>& SCCurves() const { return sc_; }

 private:
  static double Evaluate(const std::vector<ExponentialCurve>& curves, double depth_mm,
                         double speed_mps);
  std::vector<ExponentialCurve> fn0_;
  std::vector<ExponentialCurve> sc_;
};

}  // namespace seedbed::calibration
