// seedbed control: closed-loop compaction control experiments (docs/control.md).
//   seedbed control CONFIG --out run.h5 [--plot DIR]     one run, or every run of `runs:`
//   seedbed control --table2 CONFIG --out DIR            the paper's Table 2 (fit + predictions)
// Ctrl-C (SIGINT, SIGTERM) stops a run at the next sample and writes the checkpoint
// <out without .h5>.checkpoint.h5; `--resume` continues from it.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "experiments/control/experiment.h"
#include "experiments/control/fis_export.h"
#include "experiments/control/fuzzy_controller.h"
#include "experiments/control/run_output.h"
#include "experiments/control/table2.h"
#include "seedbed/core/config.h"
#include "seedbed/core/log.h"
#include "seedbed/io/atomic_file.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {

struct ControlArgs {
  ConfigArgs config;
  std::string out;
  std::string plot;
  bool table2 = false;
  bool resume = false;
  double checkpoint_interval_s = 0;
};

std::atomic<bool> g_stop{false};
void OnControlStop(int) { g_stop = true; }

std::string CheckpointPath(const std::string& out) {
  const bool h5 = out.size() > 3 && out.substr(out.size() - 3) == ".h5";
  return (h5 ? out.substr(0, out.size() - 3) : out) + ".checkpoint.h5";
}

void WriteText(const std::string& path, const std::string& text) {
  io::WriteFileAtomically(path, [&](const std::string& temp) {
    std::ofstream f(temp);
    f << text;
    f.close();
    if (!f) Fail("cannot write ", temp);
  });
}

std::string Cell(double x, const char* format) {
  if (std::isnan(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

void RunTable2Command(const ControlArgs& args) {
  Config root = Config::LoadFile(args.config.path, args.config.overrides);
  const auto result = experiments::RunTable2(root);
  std::filesystem::create_directories(args.out);
  const std::string dir = args.out + "/";
  WriteText(dir + "table2.csv", experiments::Table2Csv(result));
  const std::string md = experiments::Table2Markdown(result);
  WriteText(dir + "table2.md", md);
  if (!result.parameters.empty())
    WriteText(dir + "table2_fitted.yaml", experiments::FittedYaml(result));
  WriteText(dir + "table2_config.yaml", result.base_config);
  std::fputs(md.c_str(), stdout);
  log::Info("table2: wrote ", dir, "table2.{csv,md}");
}

void RunControlCommand(const ControlArgs& args) {
  Config root = Config::LoadFile(args.config.path, args.config.overrides);
  const std::string document = root.Dump();
  experiments::CheckpointOptions checkpoint;
  checkpoint.path = CheckpointPath(args.out);
  checkpoint.resume = args.resume;
  checkpoint.interval_s = args.checkpoint_interval_s;
  checkpoint.stop = [](std::size_t, std::size_t) { return g_stop.load(); };
  std::signal(SIGINT, OnControlStop);
  std::signal(SIGTERM, OnControlStop);
  experiments::ExperimentsOutcome outcome =
      experiments::RunExperiments(root, checkpoint, experiments::BuiltinPlants(), true);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!outcome.completed) {
    log::Info("control: stopped; ", args.out, " is not written (continue with --resume)");
    return;
  }
  std::vector<experiments::NamedRun> runs;
  for (auto& run : outcome.runs) {
    experiments::NamedRun named;
    named.run = std::move(run);
    if (named.run.result.controller == "fuzzy") {
      // Rebuild the options from the resolved config for the export.
      Config resolved = Config::FromString(named.run.resolved_config);
      Config ctrl = resolved.Child("controller");
      named.controller_fll = experiments::ExportFll(experiments::FuzzyOptions::FromConfig(
          ctrl.Child("fuzzy"), ctrl.Positive("sample_period_s", 0.025)));
    }
    runs.push_back(std::move(named));
  }
  experiments::WriteRunsH5(args.out, runs, document);

  std::printf("%-22s %-9s %7s %7s %7s %8s %8s %9s %7s %7s %8s %6s\n", "run", "control", "SC_kPa",
              "std", "cv_%", "in_band", "reached", "IAE_Ns", "F_mean", "F_std", "travel", "moves");
  for (const auto& named : runs) {
    const auto& r = named.run.result;
    const auto& m = r.metrics;
    std::printf("%-22s %-9s %7s %7s %7s %8s %8s %9s %7s %7s %8s %6d\n", r.options.name.c_str(),
                r.controller.c_str(), Cell(m.sc_mean_kPa, "%.1f").c_str(),
                Cell(m.sc_std_kPa, "%.1f").c_str(), Cell(m.sc_cv_percent, "%.2f").c_str(),
                Cell(m.within_band_fraction, "%.3f").c_str(),
                Cell(m.within_band_after_reach_fraction, "%.3f").c_str(),
                Cell(m.iae_Ns, "%.0f").c_str(), Cell(m.force_mean_N, "%.0f").c_str(),
                Cell(m.force_std_N, "%.0f").c_str(), Cell(m.rod_travel_mm, "%.1f").c_str(),
                m.moves);
  }
  log::Info("wrote ", args.out);
  if (!args.plot.empty()) experiments::PlotRuns(args.out, args.plot);
}

}  // namespace

void AddControlCommand(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "control", "Closed-loop compaction control: one field run (or a list), or Table 2");
  auto args = std::make_shared<ControlArgs>();
  AddConfigArgs(*sub, args->config);
  sub->add_option("--out,-o", args->out,
                  "Output HDF5 file (run.h5); with --table2 the output directory")
      ->required();
  sub->add_option("--plot", args->plot, "Also draw the Fig. 12 panels and per-run plots into DIR");
  sub->add_flag("--table2", args->table2,
                "Reproduce the paper's Table 2: fit the constant-depth rows, predict the rest");
  sub->add_flag("--resume", args->resume,
                "Continue from the checkpoint <out without .h5>.checkpoint.h5 if there is one");
  sub->add_option("--checkpoint-interval", args->checkpoint_interval_s,
                  "Also write the checkpoint every S seconds of run time (default: only when "
                  "stopped by Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  sub->callback([args] {
    if (args->table2) {
      if (!args->plot.empty()) Fail("--plot is not used with --table2");
      if (args->resume) Fail("--resume is not used with --table2");
      RunTable2Command(*args);
    } else {
      RunControlCommand(*args);
    }
  });
}

}  // namespace seedbed::cli
