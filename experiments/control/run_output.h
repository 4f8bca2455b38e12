// Output of controller experiments: one HDF5 file per `seedbed control` call, and the Fig. 12
// plots drawn from it by scripts/plot_control.py.
//
// HDF5 layout (h5py: f["runs/test1/series/force_N"][:]):
//   /                         attrs seedbed_version, command; dataset config (the document as
//   given) /runs/<name>/             attrs controller, plant, speed_mps, track_length_m, lead_in_m,
//   seed,
//                             sample_period_s, band_N, initial_rod_mm
//     config                  the run's resolved config (YAML, every default filled in)
//     controller_fll          fuzzy controller only: its fuzzylite export
//     series/<column>         one value per controller sample: time_s, travel_m, force_N,
//                             setpoint_N, e_N, ec_N, e_norm, ec_norm, output, label (-3 NB ...
//                             3 PB), weight_s, c0_s, drive_cmd_s, rod_mm, moving,
//                             roller_height_mm, depth_mm, true_force_N, compactness_kPa
//     readings/position_m, readings/compactness_kPa     the penetrometer readings
//     metrics                 attrs: see Metrics (closed_loop.h); NaN where not applicable
//     plant_info              attrs: Plant::Info()
#pragma once

#include <string>
#include <vector>

#include "experiments/control/experiment.h"

namespace seedbed::experiments {

struct NamedRun {
  ExperimentResult run;
  std::string controller_fll;  // empty unless the controller is fuzzy
};

// Writes atomically (an earlier file at `path` survives a failure).
void WriteRunsH5(const std::string& path, const std::vector<NamedRun>& runs,
                 const std::string& document_yaml);

// Runs scripts/plot_control.py with /usr/bin/python3 (override: SEEDBED_PYTHON) on `h5_path`,
// writing PNGs into `out_dir`. The script is found through SEEDBED_PLOT_SCRIPT, then next to the
// installed binary (../share/seedbed/), then in the source tree. Error if it fails.
void PlotRuns(const std::string& h5_path, const std::string& out_dir);

}  // namespace seedbed::experiments
