// The calibration problem as `seedbed calibrate CONFIG` reads it (docs/calibration.md has every
// key with its default):
//
//   scenario: ../../configs/quickstart.yaml   # the bed/compact config the DEM runs use
//   scenario_set: {bed.length_m: 0.3}         # optional overrides of the scenario (key: value)
//   measurements: {...}                       # calibrate/measurements.h
//   parameters: [...]                         # calibrate/parameters.h (default: the five)
//   budget: {dem_runs: 40}                    # DEM runs (parameter points) in all
//   design: {initial_points: 22, seed: 1, exchanges: 4000}
//   refine: {points: 6, shrink: 0.5, max_rounds: 4, min_improvement: 0.05}
//   surrogate: {kind: auto, gp_starts: 6, include_noise: true}
//   optimiser: {starts: 8}
//   uncertainty: {scale_by_residuals: auto}   # auto: when some std was not given
//   dem: {workers: 0, threads: 0, work_dir: "", keep_files: false}
//   output: {material: "", plots: ""}         # default: beside --out
//
// ReadProblem checks everything before any run: the measurements (columns, values, at least as
// many observations as free parameters), the parameters (bounds, scales, duplicates), and the
// scenario with the parameters applied at both corners of the bounds, read as `seedbed bed` and
// `seedbed compact` read it, so that an unknown parameter key path or a value the contact model
// refuses is an error naming the key now, not hours later.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/calibrate/measurements.h"
#include "calibration/calibrate/parameters.h"
#include "calibration/calibrate/surrogate.h"
#include "seedbed/core/config.h"

namespace seedbed::calibration {

struct DesignOptions {
  int initial_points = 0;
  std::uint64_t seed = 1;
  int exchanges = 4000;
};

struct RefineOptions {
  int points = 0;       // design points per refinement round
  double shrink = 0.5;  // half-width of round r's box: shrink^r of the full range's half-width
  int max_rounds = 4;   // refinement rounds after the initial design
  double min_improvement = 0.05;  // stop when the confirmed misfit improves by less (relative)
};

struct DemOptions {
  int workers = 0;          // worker processes; 0: run the jobs in this process
  int threads = 0;          // OpenMP threads per job; 0: cores / max(workers, 1)
  std::string work_dir;     // beds and passes; default <out without .h5>.work
  bool keep_files = false;  // keep each point's bed and pass files after its results are stored
  std::string program;      // the seedbed executable for worker processes (the CLI sets it)
};

enum class CovarianceScaling { kAuto, kAlways, kNever };

struct Problem {
  std::string config_path;                      // the calibrate config file
  std::string resolved_config;                  // its resolved text (stored in calib.h5)
  std::string scenario_path;                    // absolute path of the scenario config
  std::vector<std::string> scenario_overrides;  // scenario_set + the calibration's own
  std::string resolved_scenario;                // scenario with scenario_set, as YAML (stored)
  Measurements measurements;
  std::vector<FreeParameter> params;
  int budget = 0;
  DesignOptions design;
  RefineOptions refine;
  SurrogateOptions surrogate;
  bool include_noise = true;  // surrogate noise joins the measurement std in the weights
  int optimiser_starts = 8;
  CovarianceScaling scaling = CovarianceScaling::kAuto;
  DemOptions dem;
  std::string material_out;  // default <out without .h5>_material.yaml
  std::string plots_dir;     // default <out without .h5>_plots; "none" for no plots

  int NumParams() const { return static_cast<int>(params.size()); }
  int NumObservations() const { return static_cast<int>(measurements.observations.size()); }
  // The overrides of a DEM run at physical parameter values theta.
  std::vector<std::string> RunOverrides(const Eigen::VectorXd& theta) const;
  // Whether the covariance is scaled by chi2 / (n - p).
  bool ScaleCovariance() const;
};

// Reads and checks `root` (the calibrate config); `out` is the --out file (for the defaults of
// the work directory and the output files).
Problem ReadProblem(const Config& root, const std::string& out);

}  // namespace seedbed::calibration
