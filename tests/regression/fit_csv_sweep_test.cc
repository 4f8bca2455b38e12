// The fit regression on a stored CSV sweep (tests/regression/data/csv_sweep.csv): it pins the
// fitting code itself, so the tolerance is tight (the input never changes). The DEM sweep case
// (docs/fit.md, "Plugging in the DEM sweep") uses the same machinery with a physics tolerance.
#include <gtest/gtest.h>

#include "tests/regression/fit_regression.h"

namespace seedbed::calibration::regression {
namespace {

Sweep StoredCsvSweep() {
  Sweep s = ReadSweepCsv(SEEDBED_SOURCE_DIR "/tests/regression/data/csv_sweep.csv");
  s.origin = "tests/regression/data/csv_sweep.csv";  // stored in the reference as "input"
  return s;
}

TEST(FitRegression, CsvSweep) {
  FitRegressionCase c;
  c.name = "csv_sweep";
  c.make_sweep = StoredCsvSweep;
  c.tolerance.coeff_se = 1e-3;
  c.tolerance.curve_rel = 1e-6;
  c.tolerance.curve_floor = 1e-9;
  RunFitRegression(c);
}

}  // namespace
}  // namespace seedbed::calibration::regression
