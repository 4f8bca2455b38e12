// The PNGs of a calibration, drawn by scripts/plot_calibration.py (matplotlib, Agg) from the
// calibration file, run with Debian's interpreter (/usr/bin/python3 unless the CMake cache
// variable SEEDBED_PYTHON says otherwise; the python3 first on PATH may lack matplotlib):
//   DIR/observations.png   measured against simulated (DEM at the optimum and surrogate), with
//                          the measurement std, and the residuals per observation
//   DIR/correlation.png    the parameters' correlation matrix
//   DIR/rounds.png         the DEM runs' misfit by round, and each parameter against it
#pragma once

#include <string>
#include <vector>

namespace seedbed::calibration {

// Runs the script; returns the PNGs written. Error, with the script's output, if the
// interpreter or the script is missing or the script fails.
std::vector<std::string> PlotCalibration(const std::string& calibration_h5,
                                         const std::string& out_dir);

}  // namespace seedbed::calibration
