// The paper's field comparison (Table 2, SPEC section 5) on a plant, in one call: all ten rows
// (five force-control runs, five constant-position runs), each simulated on `replicates` seeded
// fields, side by side with the paper's values.
//
// Fit (optional, on by default): chosen numeric config values (the field mapping and the
// disturbance amplitudes, any key path) are fitted with Ceres so that the five constant-depth
// rows match the paper's SC mean and std. Residuals are relative: (model - paper) / paper for the
// mean and for the std of each constant-depth row. The objective is deterministic and smooth:
// every evaluation runs the same seeds (common random numbers) and the surrogate scales
// unit-amplitude random profiles, so central numeric differences with a relative step are
// meaningful. The force-control rows are not fitted: they are predictions of the fitted model.
//
// Per row, the model mean is the mean over replicates of the run's SC mean (40 readings), the
// model std is sqrt(mean over replicates of the readings' sample variance); the spread of the
// per-replicate std (min, max) shows the sampling variability of a single 40-point run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seedbed/core/config.h"

namespace seedbed::experiments {

struct Table2Row {
  bool force_control = false;
  double speed_mps = 0;
  double rod_mm = 0;      // constant-position rows
  double setpoint_N = 0;  // force-control rows
  double paper_mean_kPa = 0, paper_std_kPa = 0, paper_cv_percent = 0;
  std::string Name() const;  // "fc_v0.95_F1600", "cd_v0.95_z285"
};

// The ten rows of the paper's Table 2 (SPEC section 5).
std::vector<Table2Row> PaperTable2();

struct FitParameter {
  std::string key;  // config key path, e.g. plant.surrogate.field.strength_factor
  double lower = 0, upper = 0;
  double initial = 0, fitted = 0;
};

struct Table2RowResult {
  Table2Row row;
  double mean_kPa = 0, std_kPa = 0, cv_percent = 0;
  double std_min_kPa = 0, std_max_kPa = 0;
  double within_band = 0;  // force-control rows: mean share of samples within the band
  double moves = 0;        // mean number of rod moves per run
};

struct Table2Result {
  std::vector<Table2RowResult> rows;
  std::vector<FitParameter> parameters;  // empty without a fit
  bool fitted = false;
  std::string fit_report;  // Ceres' brief report
  double initial_cost = 0, final_cost = 0;
  int replicates = 0;
  std::uint64_t seed = 0;
  std::string base_config;  // the resolved config of the first row, after the fit
};

// `root` is a control config (experiment.h) with a `table2:` section:
//   replicates (12), seed (2020),
//   fit: {enabled (true), max_iterations (50), relative_step (1e-4),
//         parameters: [{key, lower, upper, start (optional: the config's value)}, ...]}
// The other sections are the base of every row; each row sets run.name, run.speed_mps,
// run.seed, and either run.setpoint_N (force control, with the base controller) or
// controller.type = constant and run.initial_rod_mm = z.
Table2Result RunTable2(const Config& root);

std::string Table2Csv(const Table2Result& result);
std::string Table2Markdown(const Table2Result& result);
// The fitted values as a YAML fragment in the config's own layout.
std::string FittedYaml(const Table2Result& result);

}  // namespace seedbed::experiments
