// A controller experiment from a YAML config: the run, the controller, the actuator and the
// plant, each from its own section (docs/control.md lists every key):
//
//   run:        name, speed_mps, track_length_m, lead_in_m, seed, initial_rod_mm, readings,
//               setpoint_N (a constant) or setpoint: [{time_s, setpoint_N}, ...] (steps)
//   controller: type (fuzzy | pid | constant), sample_period_s, fuzzy: {...}, pid: {...}
//   actuator:   rod speed, drive force, rod limits, linkage: {...}
//   plant:      type (surrogate | any registered plant), <type>: {...}
//   metrics:    band_N, contact_force_N, contact_hold_s
//
// A config may instead hold `runs:`, a list of mappings in the same layout, each merged over the
// rest of the document (mappings key by key, anything else replaced) to give one run each; every
// run needs its own run.name. Unknown keys are errors in every run.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "experiments/control/actuator.h"
#include "experiments/control/closed_loop.h"
#include "experiments/control/controller.h"
#include "experiments/control/plant.h"
#include "seedbed/core/config.h"

namespace seedbed::experiments {

struct Experiment {
  RunOptions run;
  std::unique_ptr<Controller> controller;
  CylinderOptions cylinder;
  std::unique_ptr<Plant> plant;
};

// Reads every section of one run's config and checks that no key is left unread. A controller
// other than `constant` needs a set point.
Experiment BuildExperiment(const Config& config, const PlantRegistry& plants = BuiltinPlants());

struct ExperimentResult {
  RunResult result;
  std::string resolved_config;  // the run's config with every default filled in (YAML)
};

// `progress` shows a progress bar while the run goes.
ExperimentResult RunExperiment(const Config& config, const PlantRegistry& plants = BuiltinPlants(),
                               bool progress = false);

// The run configs a document describes: itself, or one per element of `runs:`.
std::vector<Config> ExpandRuns(const Config& root);

// Checkpoints of a document's runs (SPEC section 6).
struct CheckpointOptions {
  std::string path;       // checkpoint file; empty: no checkpoints
  bool resume = false;    // continue from `path` if it exists (else start afresh)
  double interval_s = 0;  // also write one every interval_s of run time (0: only when stopped)
  // Polled after every sample with (run index, samples done in that run): true writes a
  // checkpoint and stops. Empty: never stops.
  std::function<bool(std::size_t, std::size_t)> stop;
};

struct ExperimentsOutcome {
  std::vector<ExperimentResult> runs;  // the finished runs, in the document's order
  bool completed = false;              // false: stopped; the checkpoint holds the rest
};

// Runs every run of `root` (ExpandRuns) with checkpoints. The checkpoint holds the document,
// the finished runs' series, readings and plant facts, and the run in progress (plant, loop,
// controller, cylinder); resuming checks that the document is the same and continues to the
// bit. The checkpoint is removed when every run has finished.
ExperimentsOutcome RunExperiments(const Config& root, const CheckpointOptions& checkpoint,
                                  const PlantRegistry& plants = BuiltinPlants(),
                                  bool progress = false);

}  // namespace seedbed::experiments
