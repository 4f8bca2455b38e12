// `seedbed calibrate`: EEPA and material parameters from measured compactness (SPEC section 1,
// issue 6; docs/calibration.md). The method, every step recorded in the output file:
//
//   0. Read and check everything (calibrate/problem.h) before any DEM run.
//   1. Round 0: a maximin Latin-hypercube design of `design.initial_points` parameter points
//      over the bounds (calibrate/lhs.h). Each point is one DEM run: a bed made with its
//      parameters (one bed per point: the packing, its bulk density and its surface height, which
//      defines h = 0, all depend on friction, adhesion and stiffness, so a bed made with other
//      parameters would be a different soil; the bed seed is the scenario's for every point,
//      common random numbers that keep the packing noise out of the differences between points)
//      and compaction passes at the measurement conditions (calibrate/measurements.h). Jobs run
//      on an Executor (calibrate/executor.h: this process, worker processes, MPI ranks); every
//      finished point is written to the output file at once, so a stopped calibration resumes.
//   2. A surrogate of every observation over the parameters (calibrate/surrogate.h), with its
//      leave-one-out cross-validation.
//   3. Ceres least squares on the surrogates, weighted by the measurement std (with the
//      surrogate's noise estimate added, `surrogate.include_noise`), within the bounds
//      (calibrate/least_squares.h).
//   4. A DEM run at the optimum to confirm it; then refinement rounds: a smaller Latin hypercube
//      around the optimum (half-width shrink^r of the range), refit, optimise, confirm, until the
//      confirmed misfit improves by less than `refine.min_improvement`, `refine.max_rounds` is
//      reached or the budget is spent. The result is the optimum whose confirmation run had the
//      lowest misfit.
//   5. Uncertainty at that optimum (final surrogates): covariance (ceres::Covariance), standard
//      errors, correlations and the identifiability report (calibrate/identifiability.h).
//   6. The material file (YAML: the scenario's materials and contact sections at the calibrated
//      values; any config can `include:` it) and plots.
//
// The misfit of a point is chi2 = sum_k ((DEM_k - measured_k) / std_k)^2 over the observations,
// with the measurement std alone.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "calibration/calibrate/executor.h"
#include "calibration/calibrate/identifiability.h"
#include "calibration/calibrate/problem.h"

namespace seedbed::calibration {

// The results of one compaction pass of a DEM run.
struct PassRecord {
  double Fn0_N = 0, Fn0_std_N = 0, SC_kPa = 0, SC_mean_kPa = 0, SC_std_kPa = 0, wall_s = 0;
};

// One DEM run: a parameter point.
struct PointRecord {
  int round = 0;
  std::string role = "design";     // design | confirm
  std::string status = "pending";  // pending | done | failed
  std::string message;             // why it failed
  Eigen::VectorXd u, theta;
  double bed_surface_mm = 0, bed_solid_fraction = 0, bed_wall_s = 0;
  int clumps = 0;
  std::vector<PassRecord> passes;     // in Measurements::Passes() order
  Eigen::VectorXd observations;       // one per measurement observation
  Eigen::VectorXd setpoint_depth_mm;  // per observation: the set point's depth (nan otherwise)
  double wall_s = 0;                  // sum of its jobs' wall times
  bool Done() const { return status == "done"; }
};

struct SurrogateSummary {
  std::string kind, description;
  double loo_rmse = 0, loo_q2 = 0, loo_max_abs = 0, noise_std = 0;
};

struct RoundRecord {
  int index = 0;
  Eigen::VectorXd box_lower, box_upper;  // unit coordinates of its design
  std::vector<int> design_points;        // point indices
  int fitted_points = 0;                 // runs the surrogates were fitted to
  std::vector<SurrogateSummary> surrogates;
  Eigen::VectorXd sigma;  // weights of the least squares
  Eigen::VectorXd optimum_u, optimum_theta, predicted;
  double chi2_surrogate = 0;
  int confirm_point = -1;
  double chi2_confirmed = 0;  // nan when the confirmation failed
  std::string note;           // why the calibration stopped after it, if it did
};

struct CalibrationResult {
  bool complete = false;  // false: stopped (resume with --resume)
  int chosen_round = -1;
  int chosen_point = -1;
  Eigen::VectorXd theta;
  Identifiability identifiability;
  double covariance_scale = 1;                            // chi2 / (n - p) when scaled
  Eigen::VectorXd measured, sigma, simulated, surrogate;  // per observation
  std::vector<SurrogateSummary> surrogates;  // the final surrogates (every run), per observation
  double chi2 = 0;                           // confirmed misfit of the chosen point
  double rms_relative = 0;  // sqrt(mean ((DEM - measured) / measured)^2) where measured != 0
  int dem_runs = 0;         // points run (done or failed), this and earlier invocations
  double dem_wall_s = 0;    // sum of the runs' wall times
  double wall_s = 0;        // this invocation
  std::string material_yaml;
  std::vector<std::string> plots;
  std::string Summary(const Problem& problem) const;  // what the CLI prints
};

struct CalibrateOptions {
  bool resume = false;
  bool plots = true;
  // Start at most this many new DEM runs in this invocation (< 0: no limit), then stop as if
  // interrupted, once the started ones are finished: for batch jobs with a time limit (resume
  // with `resume`) and for tests of resuming.
  int max_new_runs = -1;
};

// Runs the calibration into `out` (HDF5, written atomically after every change). With `resume`
// an earlier `out` of the same problem continues: its finished runs are reused, interrupted
// runs continue from their checkpoints. Without it an existing `out` is an error. Error for
// bad input (before any run), a different problem in `out`, and when too many runs fail.
CalibrationResult Calibrate(const Problem& problem, const std::string& out, Executor& executor,
                            const CalibrateOptions& options = {});

// The material file for the parameter values theta: the scenario's materials and contact
// sections (with scenario_set) at those values, as YAML with a comment header.
std::string MaterialYaml(const Problem& problem, const Eigen::VectorXd& theta,
                         const std::string& header);

}  // namespace seedbed::calibration
