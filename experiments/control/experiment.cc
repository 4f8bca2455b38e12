#include "experiments/control/experiment.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "seedbed/core/error.h"
#include "seedbed/core/log.h"
#include "seedbed/io/h5.h"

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

namespace {

void WriteFinishedRun(io::Group& g, const ExperimentResult& run) {
  const RunResult& r = run.result;
  g.SetAttribute("name", r.options.name);
  g.WriteString("resolved_config", run.resolved_config);
  io::Group series = g.CreateGroup("series");
  WriteSeries(series, r.series);
  g.WriteVector("reading_position_m", r.reading_position_m);
  g.WriteVector("reading_sc_kPa", r.reading_sc_kPa);
  std::vector<std::string> keys, values;
  for (const auto& [k, v] : r.plant_info) keys.push_back(k), values.push_back(v);
  if (!keys.empty()) {
    g.WriteStrings("plant_info_keys", keys);
    g.WriteStrings("plant_info_values", values);
  }
}

ExperimentResult ReadFinishedRun(const io::Group& g, const Config& config,
                                 const PlantRegistry& plants) {
  Experiment ex = BuildExperiment(config, plants);
  ExperimentResult out;
  RunResult& r = out.result;
  if (g.Attribute<std::string>("name") != ex.run.name) {
    Fail(g.FileName(), ": finished run '", g.Attribute<std::string>("name"),
         "' is not the config's run '", ex.run.name, "'");
  }
  r.options = ex.run;
  r.controller = ex.controller->Name();
  r.plant = ex.plant->Name();
  r.sample_period_s = ex.controller->SamplePeriod_s();
  r.series = ReadSeries(g.OpenGroup("series"));
  r.reading_position_m = g.ReadVector<double>("reading_position_m");
  r.reading_sc_kPa = g.ReadVector<double>("reading_sc_kPa", r.reading_position_m.size());
  if (g.Exists("plant_info_keys")) {
    const auto keys = g.ReadStrings("plant_info_keys");
    const auto values = g.ReadStrings("plant_info_values");
    if (keys.size() != values.size()) Fail(g.FileName(), ": ", g.Path(), ": plant facts differ");
    for (std::size_t i = 0; i < keys.size(); ++i) r.plant_info.emplace_back(keys[i], values[i]);
  }
  r.metrics = ComputeMetrics(r.options, r.series, r.reading_sc_kPa, r.sample_period_s);
  out.resolved_config = g.ReadString("resolved_config");
  return out;
}

}  // namespace

ExperimentsOutcome RunExperiments(const Config& root, const CheckpointOptions& checkpoint,
                                  const PlantRegistry& plants, bool progress) {
  const std::string document = root.Dump();
  const std::vector<Config> configs = ExpandRuns(root);
  ExperimentsOutcome outcome;
  std::size_t first = 0;
  const bool resume =
      checkpoint.resume && !checkpoint.path.empty() && std::filesystem::exists(checkpoint.path);
  if (resume) {
    io::H5File f = io::H5File::OpenRead(checkpoint.path);
    if (!f.Exists("extra/control/loop")) {
      Fail(checkpoint.path, ": not a checkpoint of 'seedbed control'");
    }
    const io::Group control = f.OpenGroup("extra/control");
    if (control.ReadString("document") != document) {
      Fail(checkpoint.path,
           ": was written for another config (the document or its --set overrides differ); "
           "remove it or run without --resume");
    }
    first = static_cast<std::size_t>(control.Attribute<std::int64_t>("run_index"));
    if (first >= configs.size()) Fail(checkpoint.path, ": run index out of range");
    for (std::size_t i = 0; i < first; ++i) {
      outcome.runs.push_back(
          ReadFinishedRun(control.OpenGroup(StrCat("finished/", i)), configs[i], plants));
    }
    log::Info("resuming from ", checkpoint.path, " (run ", first + 1, " of ", configs.size(), ")");
  }
  for (std::size_t i = first; i < configs.size(); ++i) {
    const Config& config = configs[i];
    Experiment ex = BuildExperiment(config, plants);
    ex.run.progress = progress;
    ElectricCylinder cylinder(ex.cylinder, ex.run.initial_rod_mm);
    ClosedLoop loop(ex.run, *ex.controller, cylinder, *ex.plant);
    if (resume && i == first) {
      loop.Resume(checkpoint.path);
    } else {
      loop.Start();
    }
    const double dt = loop.SamplePeriod_s();
    auto write = [&] {
      loop.WriteCheckpoint(checkpoint.path, [&](io::Group& control) {
        control.WriteString("document", document);
        control.SetAttribute("run_index", static_cast<std::int64_t>(i));
        for (std::size_t j = 0; j < outcome.runs.size(); ++j) {
          io::Group g = control.CreateGroup(StrCat("finished/", j));
          WriteFinishedRun(g, outcome.runs[j]);
        }
      });
    };
    while (!loop.Done()) {
      loop.Step();
      const std::size_t k = loop.SamplesDone();
      if (checkpoint.path.empty() || loop.Done()) continue;
      if (checkpoint.stop && checkpoint.stop(i, k)) {
        write();
        log::Info("control: stopped in run '", ex.run.name, "' after ", k, " of ",
                  loop.TotalSamples(), " samples; checkpoint ", checkpoint.path,
                  " (continue with --resume)");
        return outcome;
      }
      if (checkpoint.interval_s > 0 &&
          std::floor(static_cast<double>(k) * dt / checkpoint.interval_s) >
              std::floor(static_cast<double>(k - 1) * dt / checkpoint.interval_s)) {
        write();
      }
    }
    ExperimentResult r;
    r.result = loop.Finish();
    r.resolved_config = config.Dump();
    outcome.runs.push_back(std::move(r));
  }
  if (!checkpoint.path.empty()) std::filesystem::remove(checkpoint.path);
  outcome.completed = true;
  return outcome;
}

}  // namespace seedbed::experiments
