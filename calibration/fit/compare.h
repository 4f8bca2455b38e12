// Regression comparison of two sweep fits: a stored reference and a fresh result (docs/fit.md,
// "Regression tests"). A curve passes when both hold:
//   coefficients  |p_new - p_ref| <= coeff_se * se_ref   for each parameter (se_ref: the
//                 reference's standard error, so a worse new fit cannot widen the tolerance)
//   curve values  |f_new(x) - f_ref(x)| <= curve_rel * |f_ref(x)| + curve_floor * max|f_ref|
//                 at curve_points x evenly spread over the reference data's x range
// and the two fits cover the same groups (the same speeds and depths in each family, and the
// SC(Fn0) fit in both or neither). The report prints, for every curve, the old and new
// coefficients with their standard errors and the old and new curve values, flagging each
// entry outside its tolerance.
#pragma once

#include <string>

#include "calibration/fit/sweep_fit.h"

namespace seedbed::calibration {

struct RegressionTolerance {
  double coeff_se = 3.0;      // coefficient difference, in the reference's standard errors
  double curve_rel = 0.05;    // curve difference, relative to the reference value
  double curve_floor = 0.01;  // plus this fraction of the curve's largest |value| (near zero)
  int curve_points = 7;       // evaluation points per curve (>= 2)
};

struct FitComparison {
  bool ok = true;
  int curves = 0;      // curves compared
  int failures = 0;    // curves (or groups) that failed
  std::string report;  // human-readable table, always filled
};

// Error if a tolerance is negative or curve_points < 2.
FitComparison CompareSweepFits(const SweepFit& reference, const SweepFit& current,
                               const RegressionTolerance& tolerance = {});

}  // namespace seedbed::calibration
