// Regression tests on fitted curves (docs/fit.md, "Regression tests").
//
// A case produces a sweep (from a stored CSV, or by running a small DEM sweep), fits it with
// FitSweep and compares the result with the reference tests/regression/data/<name>.fit.json
// (a fit.json as `seedbed fit` writes it) using CompareSweepFits and the case's explicit
// tolerance. A failure prints the comparison report: old and new coefficients with their
// standard errors, and old and new curve values, each out-of-tolerance entry flagged.
//
// After an intended change, regenerate every reference with one command (then review and commit
// the diff of tests/regression/data/):
//   SEEDBED_REGENERATE_REFERENCE=1 ctest --test-dir build -R '^FitRegression\.'
// In that mode each case writes its reference from the current code and reports itself skipped.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "calibration/fit/compare.h"
#include "calibration/fit/fit_io.h"
#include "calibration/fit/sweep.h"
#include "calibration/fit/sweep_fit.h"

namespace seedbed::calibration::regression {

inline constexpr const char* kRegenerateCommand =
    "SEEDBED_REGENERATE_REFERENCE=1 ctest --test-dir build -R '^FitRegression\\.'";

struct FitRegressionCase {
  std::string name;                   // reference file: <reference_dir>/<name>.fit.json
  std::function<Sweep()> make_sweep;  // the sweep to fit (its origin is stored as "input")
  FitOptions options;
  RegressionTolerance tolerance;
  std::string reference_dir = SEEDBED_SOURCE_DIR "/tests/regression/data";

  std::string ReferencePath() const {
    return (std::filesystem::path(reference_dir) / (name + ".fit.json")).string();
  }
};

enum class RegressionMode { kCompare, kRegenerate };

// kRegenerate when SEEDBED_REGENERATE_REFERENCE=1 is set, kCompare otherwise.
inline RegressionMode ModeFromEnvironment() {
  const char* v = std::getenv("SEEDBED_REGENERATE_REFERENCE");
  return v != nullptr && std::string(v) == "1" ? RegressionMode::kRegenerate
                                               : RegressionMode::kCompare;
}

// Fits the case's sweep with the current code and writes it as the reference; returns the path.
inline std::string WriteReference(const FitRegressionCase& c) {
  WriteFitJson(FitSweep(c.make_sweep(), c.options), c.ReferencePath());
  return c.ReferencePath();
}

// Runs the case: fits the sweep, then compares with the reference (a non-fatal test failure
// carrying the report when outside the tolerance or when the reference is missing) or, in
// kRegenerate mode, writes the reference and skips the test.
inline void RunFitRegression(const FitRegressionCase& c,
                             RegressionMode mode = ModeFromEnvironment()) {
  if (mode == RegressionMode::kRegenerate) {
    GTEST_SKIP() << "regenerated the reference " << WriteReference(c) << " (review with git diff)";
  }
  const SweepFit current = FitSweep(c.make_sweep(), c.options);
  const std::string path = c.ReferencePath();
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "fit regression '" << c.name << "': no reference " << path
                  << "\ncreate it from the current code with:\n  " << kRegenerateCommand;
    return;
  }
  const FitComparison comparison = CompareSweepFits(ReadFitJson(path), current, c.tolerance);
  if (!comparison.ok) {
    ADD_FAILURE() << "fit regression '" << c.name << "' against " << path << ":\n"
                  << comparison.report
                  << "\nif the change is intended, regenerate the references with:\n  "
                  << kRegenerateCommand;
  } else {
    std::printf("fit regression '%s': %d curves within tolerance of %s\n", c.name.c_str(),
                comparison.curves, path.c_str());
  }
}

}  // namespace seedbed::calibration::regression
