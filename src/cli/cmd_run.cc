// seedbed run CONFIG: a generic scene from a config file (an imported or generated packing,
// walls and moving geometry, materials, contact laws) for a number of steps or a duration.
// Ends with one summary line that includes the throughput in sphere-steps per second.
#include <cstdio>
#include <filesystem>

#include "seedbed/core/config.h"
#include "seedbed/core/log.h"
#include "seedbed/scenario/run_context.h"
#include "seedbed/scenario/scene.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {

struct RunArgs {
  ConfigArgs config;
  std::string out;
  int threads = 0;
  bool resume = false;
};

void Run(const RunArgs& args) {
  ApplyThreads(args.threads);
  Config root = Config::LoadFile(args.config.path, args.config.overrides);
  Config output_node = root.ChildOrEmpty("output");
  if (!args.out.empty()) output_node.Get<std::string>("file", args.out);
  scenario::OutputOptions output = scenario::OutputOptions::FromConfig(output_node);
  if (!args.out.empty()) output.file = args.out;
  const bool resume = args.resume && std::filesystem::exists(output.CheckpointPath());
  if (args.resume && !resume)
    log::Info("no checkpoint at ", output.CheckpointPath(), ": starting anew");
  auto scene = scenario::Scene::FromConfig(
      root, resume ? scenario::Scene::Particles::kNone : scenario::Scene::Particles::kFromConfig);
  Config run = root.ChildOrEmpty("run");
  const bool by_steps = run.Has("steps");
  const long steps = run.Get<long>("steps", 0);
  const double duration = by_steps ? 0.0 : run.Positive("duration_s", 0.01);
  const long warmup = run.Get<long>("warmup_steps", 0);
  if (steps < 0 || warmup < 0) Fail(root.Origin(), ": run.steps and run.warmup_steps must be >= 0");
  sensors::RecorderOptions sensors =
      sensors::RecorderOptions::FromConfig(root.ChildOrEmpty("sensors"));
  root.CheckAllUsed();

  scenario::RunContext context(*scene, output, sensors, "run", resume);
  dynamics::World& world = scene->world();
  log::Info("run: ", world.store().NumClumps(), " clumps, ", world.store().NumSpheres(),
            " spheres, ", world.geometries().size(), " geometries");
  bool completed = true;
  if (warmup > 0 && !context.resumed()) {
    completed = context.Advance(-1, "warm-up", {}, warmup);
    context.ResetSummary();
  }
  if (completed) {
    if (by_steps) {
      const std::int64_t left = steps + (context.resumed() ? 0 : warmup) - world.step();
      completed = context.Advance(-1, "run", {}, std::max<std::int64_t>(0, left));
    } else {
      completed = context.Advance(duration, "run");
    }
  }
  context.Finish(completed);
  std::printf("%s\n", context.summary_line().c_str());
  std::printf("output: %s\n", output.file.c_str());
  if (!completed) {
    std::printf("stopped; resume with: seedbed run %s --resume\n", args.config.path.c_str());
  }
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "Run a scene from a config file (packing, walls, moving geometry) and report its throughput");
  AddConfigArgs(*sub, args->config);
  sub->add_option("--out,-o", args->out, "Output HDF5 file (default: output.file of the config)");
  sub->add_flag("--resume", args->resume, "Continue from the run's checkpoint if there is one");
  AddThreadsOption(*sub, args->threads);
  sub->callback([args] { Run(*args); });
}

}  // namespace seedbed::cli
