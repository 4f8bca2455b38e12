#include "calibration/calibrate/problem.h"

#include <omp.h>

#include <filesystem>

#include "seedbed/core/log.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/compaction.h"
#include "seedbed/scenario/run_context.h"
#include "seedbed/scenario/scene.h"
#include "seedbed/sensors/recorder.h"

namespace seedbed::calibration {

namespace fs = std::filesystem;

namespace {

std::string WithoutH5(const std::string& out) {
  return out.size() > 3 && out.compare(out.size() - 3, 3, ".h5") == 0
             ? out.substr(0, out.size() - 3)
             : out;
}

std::string Resolve(const Config& node, std::string_view key, const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  const fs::path origin(node.OriginOf(key));
  if (p.is_relative() && fs::is_regular_file(origin, ec)) p = origin.parent_path() / p;
  return fs::absolute(p, ec).lexically_normal().string();
}

// Reads the scenario as `seedbed bed` and `seedbed compact` read it (every section they use),
// then rejects keys nobody read.
void CheckScenario(const std::string& path, const std::vector<std::string>& overrides) {
  const Config root = Config::LoadFile(path, overrides);
  const scenario::BedOptions bed = scenario::BedOptions::FromConfig(root);
  bed.bin.SetDomain(root);
  scenario::CompactionOptions::FromConfig(root);
  scenario::OutputOptions::FromConfig(root.ChildOrEmpty("output"));
  root.ChildOrEmpty("output").MarkUsed();
  sensors::RecorderOptions::FromConfig(root.ChildOrEmpty("sensors"));
  auto scene = scenario::Scene::FromConfig(root, scenario::Scene::Particles::kNone);
  for (const auto& name : bed.templates) scene->TemplateIndex(name);
  root.CheckAllUsed();
}

}  // namespace

std::vector<std::string> Problem::RunOverrides(const Eigen::VectorXd& theta) const {
  std::vector<std::string> o = scenario_overrides;
  const auto p = ParameterOverrides(params, theta);
  o.insert(o.end(), p.begin(), p.end());
  return o;
}

bool Problem::ScaleCovariance() const {
  switch (scaling) {
    case CovarianceScaling::kAlways:
      return true;
    case CovarianceScaling::kNever:
      return false;
    case CovarianceScaling::kAuto:
      break;
  }
  return !measurements.AllStdGiven();
}

Problem ReadProblem(const Config& root, const std::string& out) {
  Problem p;
  p.config_path = root.Origin();
  // The scenario and its fixed overrides.
  p.scenario_path = Resolve(root, "scenario", root.Require<std::string>("scenario"));
  std::error_code ec;
  if (!fs::is_regular_file(p.scenario_path, ec)) {
    Fail(root.OriginOf("scenario"), ": scenario = ", p.scenario_path, ": no such file");
  }
  if (root.Has("scenario_set")) {
    const Config set = root.Child("scenario_set");
    for (const auto& key : set.Keys()) {
      const YAML::Node v = set.Node()[key];
      YAML::Emitter e;
      e.SetSeqFormat(YAML::Flow);
      e.SetMapFormat(YAML::Flow);
      e << v;
      p.scenario_overrides.push_back(key + "=" + e.c_str());
    }
    set.MarkUsed();
  }
  // Calibration runs need no snapshots (first and last frame only).
  p.scenario_overrides.push_back("output.snapshot_interval_s=0");

  p.measurements = ReadMeasurements(root);
  const Config scenario = Config::LoadFile(p.scenario_path, p.scenario_overrides);
  p.resolved_scenario = scenario.Dump();
  p.params = ReadParameters(root, scenario);
  const int np = p.NumParams(), no = p.NumObservations();
  if (no < np) {
    Fail(root.Origin(), ": ", no, " observation", no == 1 ? "" : "s", " (", p.measurements.origin,
         ") for ", np, " free parameters: need at least as many observations as parameters");
  }

  const Config design = root.ChildOrEmpty("design");
  p.design.initial_points = design.Get<int>("initial_points", std::max(4 * np + 2, 8));
  if (p.design.initial_points < 3) {
    Fail(design.OriginOf("initial_points"), ": design.initial_points = ", p.design.initial_points,
         ": need at least 3 for a surrogate");
  }
  const long seed = design.Get<long>("seed", 1);
  if (seed < 0) Fail(design.OriginOf("seed"), ": design.seed = ", seed, ": must be >= 0");
  p.design.seed = static_cast<std::uint64_t>(seed);
  p.design.exchanges = design.Get<int>("exchanges", p.design.exchanges);

  const Config refine = root.ChildOrEmpty("refine");
  p.refine.points = refine.Get<int>("points", std::max(np + 1, 3));
  if (p.refine.points < 1) {
    Fail(refine.OriginOf("points"), ": refine.points = ", p.refine.points, ": must be >= 1");
  }
  p.refine.shrink = refine.InRange("shrink", p.refine.shrink, 0.05, 1.0);
  p.refine.max_rounds = refine.Get<int>("max_rounds", p.refine.max_rounds);
  if (p.refine.max_rounds < 0) {
    Fail(refine.OriginOf("max_rounds"), ": refine.max_rounds must be >= 0");
  }
  p.refine.min_improvement = refine.InRange("min_improvement", p.refine.min_improvement, 0, 1);

  const Config budget = root.ChildOrEmpty("budget");
  p.budget = budget.Get<int>(
      "dem_runs", p.design.initial_points + 1 + p.refine.max_rounds * (p.refine.points + 1));
  if (p.budget < p.design.initial_points + 1) {
    Fail(budget.OriginOf("dem_runs"), ": budget.dem_runs = ", p.budget,
         ": must cover the initial design and its confirmation run (", p.design.initial_points + 1,
         ")");
  }

  const Config sur = root.ChildOrEmpty("surrogate");
  p.surrogate.kind = SurrogateKindFromName(sur.OneOf("kind", "auto", {"auto", "quadratic", "gp"}));
  p.surrogate.gp_starts = sur.Get<int>("gp_starts", p.surrogate.gp_starts);
  p.surrogate.seed = p.design.seed;
  p.include_noise = sur.Get<bool>("include_noise", true);
  p.optimiser_starts = root.ChildOrEmpty("optimiser").Get<int>("starts", 8);
  if (p.optimiser_starts < 1) Fail(root.Origin(), ": optimiser.starts must be >= 1");
  const std::string scaling = root.ChildOrEmpty("uncertainty")
                                  .OneOf("scale_by_residuals", "auto", {"auto", "true", "false"});
  p.scaling = scaling == "true"    ? CovarianceScaling::kAlways
              : scaling == "false" ? CovarianceScaling::kNever
                                   : CovarianceScaling::kAuto;

  const Config dem = root.ChildOrEmpty("dem");
  p.dem.workers = dem.Get<int>("workers", 0);
  if (p.dem.workers < 0) Fail(dem.OriginOf("workers"), ": dem.workers must be >= 0");
  p.dem.threads = dem.Get<int>("threads", 0);
  if (p.dem.threads < 0) Fail(dem.OriginOf("threads"), ": dem.threads must be >= 0");
  if (p.dem.threads == 0)
    p.dem.threads = std::max(1, omp_get_num_procs() / std::max(1, p.dem.workers));
  const std::string base = WithoutH5(out);
  const std::string work = dem.Get<std::string>("work_dir", "");
  p.dem.work_dir = work.empty() ? base + ".work" : Resolve(dem, "work_dir", work);
  p.dem.keep_files = dem.Get<bool>("keep_files", false);
  const Config output = root.ChildOrEmpty("output");
  const std::string material = output.Get<std::string>("material", "");
  p.material_out =
      material.empty() ? base + "_material.yaml" : Resolve(output, "material", material);
  const std::string plots = output.Get<std::string>("plots", "");
  p.plots_dir = plots.empty()     ? base + "_plots"
                : plots == "none" ? std::string("none")
                                  : Resolve(output, "plots", plots);
  root.CheckAllUsed();
  p.resolved_config = root.Dump();

  // The scenario as the DEM runs will read it: as given, then with the parameters at both
  // corners of their bounds.
  try {
    CheckScenario(p.scenario_path, p.scenario_overrides);
  } catch (const Error& e) {
    Fail("scenario ", p.scenario_path, ": ", e.what());
  }
  for (int corner = 0; corner < 2; ++corner) {
    Eigen::VectorXd theta(np);
    for (int i = 0; i < np; ++i) theta(i) = corner ? p.params[i].upper : p.params[i].lower;
    try {
      CheckScenario(p.scenario_path, p.RunOverrides(theta));
    } catch (const Error& e) {
      std::string names;
      for (const auto& pa : p.params) {
        for (const auto& k : pa.keys) names += (names.empty() ? "" : ", ") + pa.name + " -> " + k;
      }
      Fail(root.Origin(), ": parameters (", names, ") with every parameter at its ",
           corner ? "upper" : "lower", " bound: ", e.what());
    }
  }
  return p;
}

}  // namespace seedbed::calibration
