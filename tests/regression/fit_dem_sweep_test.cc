// The DEM regression of the fitted curves (docs/fit.md, "Regression tests"): a small fixed sweep
// of the compaction scenario (tests/regression/data/dem_sweep.yaml: 3 speeds x 4 depths on a
// tiny bed) is run with `seedbed sweep`'s library, fitted with FitSweep and compared with the
// stored reference tests/regression/data/dem_sweep.fit.json through RunFitRegression.
//
// The sweep is deterministic (same input, same bits, whatever the thread count), so the
// reference is reproduced exactly by unchanged physics; the tolerance is the one for physics
// changes: a change of the contact model, the integrator or the scenario that moves a fitted
// curve by more than 5 % of its value (+ 1 % of its largest value near h = 0), the criterion of
// the slice convergence study, fails. Coefficients are not compared by standard errors
// (coeff_se is set out of the way): a and b of one exponential are strongly correlated, so
// equal curves can have coefficients several standard errors apart.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "seedbed/core/config.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/sweep.h"
#include "tests/fixtures/cached_fixture.h"
#include "tests/regression/fit_regression.h"

namespace seedbed::calibration::regression {
namespace {

constexpr const char* kConfig = SEEDBED_SOURCE_DIR "/tests/regression/data/dem_sweep.yaml";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs the sweep once per build of this binary (tests/fixtures/cached_fixture.h) and reads its
// /results as `seedbed fit` would.
Sweep RunSmallDemSweep() {
  const std::string text = ReadFile(kConfig);
  const testing::CachedFixture fixture("dem_sweep", text);
  fixture.WithLock([&](const std::filesystem::path& dir) {
    scenario::SweepOptions options;
    options.out = (dir / "sweep.h5").string();
    options.resume = true;  // a later process finds the points finished
    const scenario::SweepResult r = scenario::RunSweep(Config::LoadFile(kConfig), options);
    for (const auto& p : r.points) {
      if (p.status != scenario::PointStatus::kDone) {
        Fail("dem sweep: ", p.name, " ", scenario::PointStatusName(p.status), ": ", p.message);
      }
      std::printf("%s: Fn0 = %.2f +- %.2f N, SC = %.2f +- %.2f kPa (%.1f s)\n", p.name.c_str(),
                  p.row.Fn0_N, p.row.Fn0_std_N, p.row.SC_kPa, p.row.SC_std_kPa, p.row.wall_s);
    }
  });
  Sweep s = ReadSweepH5(fixture.File("sweep.h5"));
  s.origin = "dem sweep, tests/regression/data/dem_sweep.yaml";
  s.row_origin.clear();
  return s;
}

TEST(FitRegression, DemSweep) {
  FitRegressionCase c;
  c.name = "dem_sweep";
  c.make_sweep = RunSmallDemSweep;
  c.tolerance.coeff_se = 1e6;
  c.tolerance.curve_rel = 0.05;
  c.tolerance.curve_floor = 0.01;
  RunFitRegression(c);
}

}  // namespace
}  // namespace seedbed::calibration::regression
