// seedbed sweep CONFIG --out sweep.h5 [--bed bed.h5] [--jobs N] [--resume] [--plot DIR]: the
// compaction scenario over a grid of depths and speeds (scenario/sweep.h), locally or under
// mpirun. Prints one line per point and the summary (rank 0 only under mpirun).
#include <cstdio>
#include <filesystem>

#include "seedbed/core/config.h"
#include "seedbed/core/log.h"
#include "seedbed/scenario/plots.h"
#include "seedbed/scenario/sweep.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {

struct SweepArgs {
  ConfigArgs config;
  scenario::SweepOptions options;
  std::string plot;
};

void Run(const SweepArgs& args) {
  Config root = Config::LoadFile(args.config.path, args.config.overrides);
  scenario::SweepOptions options = args.options;
  std::error_code ec;
  options.worker_program = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  const scenario::SweepResult r = scenario::RunSweep(root, options);
  if (r.rank != 0) return;
  std::printf("%-22s %8s %8s %-8s %10s %9s %9s %8s  %s\n", "point", "v_mps", "h_mm", "status",
              "Fn0_N", "SC_kPa", "SC_se", "wall_s", "message");
  for (const auto& p : r.points) {
    const bool done = p.status == scenario::PointStatus::kDone;
    std::printf("%-22s %8.4g %8.4g %-8s ", p.name.c_str(), p.speed_mps, p.depth_mm,
                scenario::PointStatusName(p.status));
    if (done) {
      std::printf("%10.1f %9.1f %9.2f %8.1f\n", p.row.Fn0_N, p.row.SC_kPa, p.row.SC_std_kPa,
                  p.row.wall_s);
    } else {
      std::printf("%10s %9s %9s %8s  %s\n", "-", "-", "-", "-", p.message.c_str());
    }
  }
  PrintResult("sweep: " + r.Describe());
  if (r.interrupted) return;
  std::printf("output: %s, %s\n", r.paths.out.c_str(), r.paths.csv.c_str());
  if (!args.plot.empty()) {
    for (const auto& png : scenario::PlotSweep(r.paths.out, args.plot)) log::Info("wrote ", png);
  }
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "Roller passes with probes over a grid of depths and speeds (config section sweep:), from "
      "one bed; in parallel (--jobs, mpirun); resumable");
  AddConfigArgs(*sub, args->config);
  sub->add_option("--out,-o", args->options.out,
                  "Merged results (HDF5); also <out>.csv, <out>_points/ and <out>_bed.h5")
      ->capture_default_str();
  sub->add_option("--bed,-b", args->options.bed,
                  "Bed made by 'seedbed bed' (default: made first, beside the output)");
  sub->add_option("--jobs", args->options.jobs,
                  "Worker processes (seedbed compact) on this machine, per MPI rank")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--threads,-j", args->options.threads,
                  "OpenMP threads per point (default: cores / (jobs x ranks on this machine))")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--resume", args->options.resume,
                "Continue a stopped sweep: skip finished points, continue interrupted ones");
  sub->add_flag("--retry-failed", args->options.retry_failed,
                "With --resume: run the points that failed again");
  sub->add_option("--plot", args->plot,
                  "Draw Figs. 7, 9 and 10 (Fn0 and SC against depth, speed, Fn0) into DIR");
  sub->callback([args] { Run(*args); });
}

}  // namespace seedbed::cli
