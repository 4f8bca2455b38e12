// All of the paper's regressions (SPEC section 4) on one sweep:
//   fn0_vs_depth  per speed   Fn0_N  = a (exp(b depth_mm) - 1), a > 0, b > 0
//   sc_vs_depth   per speed   SC_kPa = a (exp(b depth_mm) - 1), a < 0, b < 0
//   fn0_vs_speed  per depth   Fn0_N  = c0 + c1 speed_mps       (depths > 0)
//   sc_vs_fn0     all runs    SC_kPa = A ((1 + Fn0_N / B)^C - 1), A < 0, B > 0, C < 0
// SC fits are weighted by SC_std_kPa and Fn0 fits by Fn0_std_N when the sweep has them (see
// curve_fit.h for the weightings). Rows are grouped by exactly equal speed or depth.
//
// A group with too few points for its form (fewer than parameters + 1, or too few distinct
// values; e.g. Fn0(v) at a depth run at only two speeds) is skipped: it is listed in `skipped`
// with the reason and logged as a warning. So is an SC relation (SC(h) of one speed, SC(Fn0)) that
// its data do not determine: SC is the noisy measurement. Every other problem (non-finite values,
// Fn0 data the form cannot follow, a failed solve, a singular covariance) throws seedbed::Error
// naming the fit, and so does a sweep in which nothing at all can be fitted.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calibration/fit/curve_fit.h"
#include "calibration/fit/response_surface.h"
#include "calibration/fit/sweep.h"

namespace seedbed::calibration {

// One fit of a family, with the speed (m/s) or depth (mm) its group shares.
struct KeyedFit {
  double key = 0;
  CurveFit fit;
};

struct SkippedFit {
  std::string family;  // "fn0_vs_depth", "sc_vs_depth", "fn0_vs_speed" or "sc_vs_fn0"
  double key = 0;      // speed or depth of the group (0 for sc_vs_fn0)
  std::string reason;
};

struct SweepFit {
  std::string input;  // the sweep's origin
  int n_rows = 0;     // rows in the sweep
  FitOptions options;
  std::vector<KeyedFit> fn0_vs_depth;  // ascending speed
  std::vector<KeyedFit> sc_vs_depth;   // ascending speed
  std::vector<KeyedFit> fn0_vs_speed;  // ascending depth
  std::optional<CurveFit> sc_vs_fn0;
  std::vector<SkippedFit> skipped;

  // The family by its name ("fn0_vs_depth", "sc_vs_depth", "fn0_vs_speed"); Error otherwise.
  const std::vector<KeyedFit>& Family(std::string_view name) const;
  std::vector<KeyedFit>& Family(std::string_view name);
  // Fn0(h, v) and SC(h, v) from the per-speed exponential fits; Error if either family is empty.
  ResponseSurface Surface() const;
};

// The names of the keyed families in output order, and the key each is grouped by.
inline constexpr const char* kKeyedFamilies[] = {"fn0_vs_depth", "sc_vs_depth", "fn0_vs_speed"};
const char* FamilyKeyName(std::string_view family);  // "speed_mps" or "depth_mm"

SweepFit FitSweep(const Sweep& sweep, const FitOptions& options = {});

}  // namespace seedbed::calibration
