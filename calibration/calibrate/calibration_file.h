// The calibration's HDF5 file (`seedbed calibrate --out calib.h5`), rewritten atomically after
// every finished DEM run and every round, so that it is always complete and a stopped
// calibration resumes from it. Layout (docs/calibration.md, "Output file"):
//
//   /                 attributes format = "seedbed-calibration/1", seedbed_version,
//                     status (running | stopped | done | failed), dem_runs, dem_wall_s, wall_s
//   /config           calibrate (the resolved calibrate config), scenario (the resolved scenario)
//   /problem          parameters/{name, keys, lower, upper, scale, unit}
//                     observations/{quantity, label, where, speed_mps, depth_mm,
//                       force_setpoint_N, value, std, std_given}
//                     passes/{speed_mps, depth_mm}: the passes of every DEM run
//   /points           one row per DEM run: u, theta [n x P], round, role, status, message,
//                     observations, setpoint_depth_mm [n x N], wall_s, bed_surface_mm,
//                     bed_solid_fraction, clumps; passes/{Fn0_N, Fn0_std_N, SC_kPa, SC_mean_kPa,
//                     SC_std_kPa, wall_s} [n x passes]
//   /rounds/<r>       box_lower, box_upper, design_points, fitted_points, sigma, optimum_u,
//                     optimum_theta, predicted, chi2_surrogate, confirm_point, chi2_confirmed,
//                     note; surrogate/{kind, description, loo_rmse, loo_q2, loo_max_abs, noise_std}
//   /result           (when done) theta, std, std_unit, covariance, correlation,
//                     fisher_eigenvalues, fisher_eigenvectors, verdict, report, measured, sigma,
//                     simulated, surrogate, chi2, rms_relative, covariance_scale, chosen_round,
//                     chosen_point, material_yaml
#pragma once

#include <string>
#include <vector>

#include "calibration/calibrate/calibrate.h"

namespace seedbed::calibration {

void WriteCalibrationFile(const std::string& path, const Problem& problem,
                          const std::vector<PointRecord>& points,
                          const std::vector<RoundRecord>& rounds, const CalibrationResult& result,
                          const std::string& status);

// Error unless `path` is a calibration file of the same problem: the same scenario, free
// parameters, DEM passes and initial design (the measured values and their std may change).
void CheckCalibrationFile(const std::string& path, const Problem& problem);

// The finished (done or failed) DEM runs stored in `path`.
std::vector<PointRecord> ReadCalibrationPoints(const std::string& path, const Problem& problem);

}  // namespace seedbed::calibration
