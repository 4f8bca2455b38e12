#include "experiments/control/experiment.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "seedbed/core/error.h"

namespace seedbed::experiments {

namespace {

RunOptions ReadRun(const Config& run, const Config& metrics) {
  RunOptions o;
  o.name = run.Get<std::string>("name", o.name);
  if (o.name.empty() || o.name.find('/') != std::string::npos) {
    Fail(run.Origin(), ": ", run.KeyPath("name"), " = '", o.name,
         "': must be a non-empty name without '/'");
  }
  o.speed_mps = run.Positive("speed_mps", o.speed_mps);
  o.track_length_m = run.Positive("track_length_m", o.track_length_m);
  o.lead_in_m = run.NonNegative("lead_in_m", o.lead_in_m);
  if (!(o.lead_in_m < o.track_length_m)) {
    Fail(run.Origin(), ": ", run.KeyPath("lead_in_m"), " = ", o.lead_in_m,
         ": must be shorter than track_length_m = ", o.track_length_m);
  }
  const long seed = run.Get<long>("seed", 1);
  if (seed < 0) Fail(run.Origin(), ": ", run.KeyPath("seed"), " = ", seed, ": must be >= 0");
  o.seed = static_cast<std::uint64_t>(seed);
  o.initial_rod_mm = run.Get<double>("initial_rod_mm", o.initial_rod_mm);
  o.readings = run.Get<int>("readings", o.readings);
  if (o.readings < 2) {
    Fail(run.Origin(), ": ", run.KeyPath("readings"), " = ", o.readings, ": must be >= 2");
  }
  if (run.Has("setpoint_N") && run.Has("setpoint")) {
    Fail(run.Origin(), ": ", run.Path(), ": give either setpoint_N or setpoint, not both");
  }
  if (run.Has("setpoint_N")) {
    o.setpoint.push_back({0.0, run.NonNegative("setpoint_N", 0)});
  } else if (run.Has("setpoint")) {
    Config steps = run.List("setpoint");
    if (steps.Size() == 0) Fail(run.Origin(), ": ", run.KeyPath("setpoint"), ": empty list");
    for (std::size_t i = 0; i < steps.Size(); ++i) {
      Config step = steps.Element(i);
      SetpointStep s;
      s.time_s = step.NonNegative("time_s", 0);
      s.setpoint_N = step.Require<double>("setpoint_N");
      if (s.setpoint_N < 0 || (i > 0 && s.time_s <= o.setpoint.back().time_s)) {
        Fail(step.Origin(), ": ", step.Path(),
             ": set-point steps need setpoint_N >= 0 and increasing time_s");
      }
      o.setpoint.push_back(s);
    }
  }
  o.band_N = metrics.Positive("band_N", o.band_N);
  o.contact_force_N = metrics.Positive("contact_force_N", o.contact_force_N);
  o.contact_hold_s = metrics.NonNegative("contact_hold_s", o.contact_hold_s);
  return o;
}

// Mappings merge key by key; anything else in `over` replaces `base`.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    if (out[key]) {
      out[key] = Merge(out[key], kv.second);
    } else {
      out[key] = YAML::Clone(kv.second);
    }
  }
  return out;
}

}  // namespace

Experiment BuildExperiment(const Config& config, const PlantRegistry& plants) {
  Experiment ex;
  ex.run = ReadRun(config.ChildOrEmpty("run"), config.ChildOrEmpty("metrics"));
  ex.controller = MakeController(config.ChildOrEmpty("controller"));
  if (ex.controller->Name() != "constant" && ex.run.setpoint.empty()) {
    Fail(config.Origin(), ": run: the ", ex.controller->Name(),
         " controller needs a set point (run.setpoint_N or run.setpoint)");
  }
  ex.cylinder = CylinderOptions::FromConfig(config.ChildOrEmpty("actuator"));
  if (ex.run.initial_rod_mm < ex.cylinder.rod_min_mm ||
      ex.run.initial_rod_mm > ex.cylinder.rod_max_mm) {
    Fail(config.Origin(), ": run.initial_rod_mm = ", ex.run.initial_rod_mm,
         ": outside the rod limits [", ex.cylinder.rod_min_mm, ", ", ex.cylinder.rod_max_mm, "]");
  }
  ex.plant = plants.Make(config.ChildOrEmpty("plant"));
  config.CheckAllUsed();
  return ex;
}

ExperimentResult RunExperiment(const Config& config, const PlantRegistry& plants, bool progress) {
  Experiment ex = BuildExperiment(config, plants);
  ex.run.progress = progress;
  ElectricCylinder cylinder(ex.cylinder, ex.run.initial_rod_mm);
  ExperimentResult out;
  out.result = RunClosedLoop(ex.run, *ex.controller, cylinder, *ex.plant);
  out.resolved_config = config.Dump();
  return out;
}

std::vector<Config> ExpandRuns(const Config& root) {
  if (!root.Has("runs")) return {root};
  Config runs = root.List("runs");
  if (runs.Size() == 0) Fail(root.Origin(), ": runs: empty list");
  YAML::Node base = YAML::Clone(root.Node());
  base.remove("runs");
  std::vector<Config> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < runs.Size(); ++i) {
    Config element = runs.Element(i);
    if (!element.IsMap()) Fail(root.Origin(), ": runs.", i, ": must be a mapping");
    YAML::Node merged = Merge(base, element.Node());
    const std::string origin = StrCat(root.Origin(), " (runs.", i, ")");
    Config run = Config::FromString(YAML::Dump(merged), {}, origin);
    const std::string name = run.Has("run") && run.Child("run").Has("name")
                                 ? run.Child("run").Require<std::string>("name")
                                 : std::string();
    if (name.empty()) Fail(origin, ": run.name is required for each element of runs");
    if (!names.insert(name).second) Fail(origin, ": run.name '", name, "' is used twice");
    out.push_back(run);
  }
  root.MarkUsed();
  return out;
}

}  // namespace seedbed::experiments
