// What a calibration fits: observations of SC (and optionally Fn0) at measurement conditions,
// from a CSV of field data or from target curves (docs/calibration.md, "Measurements").
//
//   measurements:
//     csv: field.csv            # relative to the config file
//     relative_std: 0.05        # 1-sigma of values without a std column, as a fraction of them
//     sc: max_of_mean           # which DEM SC a measured SC is: max_of_mean (the paper's DEM
//                               # definition, max of the probes' mean force / S) or mean_of_max
//                               # (the mean of the single probes' SC, as a field penetrometer)
//     setpoint_depths_mm: [20, 50, 80]   # passes for force_setpoint_N rows (see below)
//
//   measurements:
//     curves: paper             # the paper's Fn0(h, v) and SC(h, v), or a `seedbed fit` fit.json
//     speeds_mps: [0.6, 1.0, 1.4]
//     depths_mm: [20, 40, 60, 80, 100]
//     observe: [SC_kPa, Fn0_N]
//     relative_std: 0.05
//
// CSV columns: speed_mps; depth_mm or force_setpoint_N (both columns may exist, each row gives
// exactly one, the other nan); SC_kPa; optional SC_std_kPa, Fn0_N (an observation on depth rows;
// nan where not measured), Fn0_std_N. Rows with equal conditions are replicates: one DEM pass
// serves them all.
//
// A force_setpoint_N row asks for SC at the depth where Fn0 equals the set point: every DEM run
// makes passes at the speed and each of setpoint_depths_mm, and the depth is found by monotone
// interpolation of Fn0(h) (calibrate/interpolation.h); SC is interpolated at that depth.
#pragma once

#include <string>
#include <vector>

#include "seedbed/core/config.h"

namespace seedbed::calibration {

enum class Quantity { kSC, kFn0 };
const char* QuantityName(Quantity q);  // "SC_kPa", "Fn0_N"
const char* QuantityUnit(Quantity q);  // "kPa", "N"

enum class ScDefinition { kMaxOfMean, kMeanOfMax };

struct Condition {
  double speed_mps = 0;
  double depth_mm = 0;          // depth rows
  double force_setpoint_N = 0;  // set-point rows
  bool setpoint = false;
  std::string Label() const;  // "v = 1 m/s, h = 40 mm" / "v = 0.95 m/s, F0 = 1600 N"
};

struct Observation {
  int condition = 0;  // index into Measurements::conditions
  Quantity quantity = Quantity::kSC;
  double value = 0;
  double std = 0;          // 1-sigma, > 0
  bool std_given = false;  // false: relative_std x |value|
  std::string where;       // "field.csv:7", "paper curve"
};

// One compaction pass of a DEM run: speed and depth.
struct PassCondition {
  double speed_mps = 0;
  double depth_mm = 0;
  bool operator==(const PassCondition&) const = default;
};

struct Measurements {
  std::string origin;  // the CSV file, or "paper curves" / the fit.json
  std::vector<Condition> conditions;
  std::vector<Observation> observations;
  ScDefinition sc = ScDefinition::kMaxOfMean;
  std::vector<double> setpoint_depths_mm;  // sorted, > 0
  bool AllStdGiven() const;
  std::string Label(const Observation& o) const;  // "SC_kPa at v = 1 m/s, h = 40 mm"
  // The passes every DEM run makes: each depth condition, and each set-point condition's speed
  // at every set-point depth; distinct, in a stable order.
  std::vector<PassCondition> Passes() const;
};

// Reads root.measurements (paths relative to root's file). Errors name the file, line and
// column: a missing column, a row with both or neither of depth_mm and force_setpoint_N,
// non-finite or out-of-range values (speed <= 0, depth < 0, set point <= 0, std <= 0), no rows,
// set-point rows without setpoint_depths_mm.
Measurements ReadMeasurements(const Config& root);

}  // namespace seedbed::calibration
