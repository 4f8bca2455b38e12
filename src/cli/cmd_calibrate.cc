// seedbed calibrate CONFIG --out calib.h5: EEPA and material parameters from measured
// compactness (calibration/calibrate/calibrate.h, docs/calibration.md).
#include <cstdio>
#include <filesystem>

#include "calibration/calibrate/calibrate.h"
#include "calibration/calibrate/mpi.h"
#include "seedbed/core/config.h"
#include "seedbed/core/log.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {
struct CalibrateArgs {
  ConfigArgs config;
  std::string out = "out/calib.h5";
  bool resume = false;
  int workers = -1;
  int threads = 0;
  bool no_plots = false;
  bool plots = false;
  int max_runs = -1;
};

// This program, for the worker processes.
std::string SelfPath() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) Fail("cannot find the seedbed program for worker processes (/proc/self/exe)");
  return p.string();
}

void Run(const CalibrateArgs& args) {
  using namespace calibration;
  std::unique_ptr<MpiSession> mpi;
  if (LaunchedByMpi()) {
    // Without MPI every rank would run the whole calibration into the same file.
    if (!HaveMpi()) {
      Fail(
          "calibrate: started by mpirun, but this seedbed was built without MPI "
          "(SEEDBED_HAVE_MPI): run it without mpirun (--workers N for parallel runs)");
    }
    mpi = std::make_unique<MpiSession>(nullptr, nullptr);
  }
  if (mpi && mpi->rank() > 0) {
    int threads = args.threads;
    if (threads == 0) {
      try {
        threads = Config::LoadFile(args.config.path, args.config.overrides)
                      .ChildOrEmpty("dem")
                      .Get<int>("threads", 0);
      } catch (const Error&) {
        threads = 0;  // rank 0 reports the problem and stops the workers
      }
    }
    RunMpiWorker(*mpi, threads);
    return;
  }
  // On rank 0 of an MPI job the executor exists before anything can fail, so that its
  // destructor always releases the workers.
  std::unique_ptr<Executor> executor;
  if (mpi && mpi->size() > 1) executor = MakeMpiExecutor(*mpi);
  const Config root = Config::LoadFile(args.config.path, args.config.overrides);
  Problem problem = ReadProblem(root, args.out);
  if (args.workers >= 0) problem.dem.workers = args.workers;
  if (args.threads > 0) problem.dem.threads = args.threads;
  if (!executor) {
    executor = problem.dem.workers > 0
                   ? MakeProcessExecutor(SelfPath(), problem.dem.workers, problem.dem.threads)
                   : MakeInProcessExecutor(problem.dem.threads);
  }
  const std::filesystem::path parent = std::filesystem::path(args.out).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  CalibrateOptions options;
  options.resume = args.resume;
  options.plots = !args.no_plots;
  options.max_new_runs = args.max_runs;
  if (args.plots && problem.plots_dir == "none") {
    // --plot asks for the plots even when the config turned them off: beside --out.
    const std::string out = args.out;
    problem.plots_dir = (out.size() > 3 && out.compare(out.size() - 3, 3, ".h5") == 0
                             ? out.substr(0, out.size() - 3)
                             : out) +
                        "_plots";
  }
  const CalibrationResult r = Calibrate(problem, args.out, *executor, options);
  std::printf("%s", r.Summary(problem).c_str());
  std::printf("output: %s\n", args.out.c_str());
  if (r.complete) {
    std::printf("material: %s\n", problem.material_out.c_str());
    for (const auto& p : r.plots) std::printf("plot: %s\n", p.c_str());
  }
}
}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* sub = app.add_subcommand(
      "calibrate",
      "Calibrate EEPA and material parameters to measured compactness (DEM design, surrogate, "
      "least squares, uncertainty); write the calibration and a material file");
  AddConfigArgs(*sub, args->config);
  sub->add_option("--out,-o", args->out, "Calibration file to write (HDF5)")->capture_default_str();
  sub->add_flag("--resume", args->resume,
                "Continue an earlier calibration in --out (its DEM runs are reused)");
  sub->add_option("--workers", args->workers,
                  "Worker processes for the DEM runs (default: dem.workers; 0 = this process)")
      ->check(CLI::NonNegativeNumber);
  AddThreadsOption(*sub, args->threads);
  sub->add_flag("--plot,--plots", args->plots,
                "Draw the PNGs (measured against simulated, correlations, rounds) even when "
                "output.plots is none (they are drawn by default)");
  sub->add_flag("--no-plots", args->no_plots, "Do not draw the PNGs")->excludes("--plot");
  sub->add_option("--max-runs", args->max_runs,
                  "Start at most this many new DEM runs, then stop (continue with --resume)")
      ->check(CLI::NonNegativeNumber);
  sub->callback([args] { Run(*args); });
}

}  // namespace seedbed::cli
