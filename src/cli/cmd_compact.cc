// seedbed compact CONFIG --bed bed.h5 --speed V --depth H --out pass.h5 [--plot DIR]: one
// roller pass with penetrometer probes (scenario/compaction.h); --plot draws Figs. 6 and 8
// (scenario/plots.h).
#include <cstdio>

#include "seedbed/core/config.h"
#include "seedbed/core/log.h"
#include "seedbed/scenario/compaction.h"
#include "seedbed/scenario/plots.h"
#include "seedbed/scenario/run_context.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {
struct CompactArgs {
  ConfigArgs config;
  std::string bed = "out/bed.h5";
  std::string out = "out/pass.h5";
  std::string plot;
  double speed = 1.0;
  double depth = 40;
  int threads = 0;
  bool resume = false;
};
}  // namespace

void AddCompactCommand(CLI::App& app) {
  auto args = std::make_shared<CompactArgs>();
  CLI::App* sub = app.add_subcommand(
      "compact", "One roller pass over a settled bed at a speed and depth, then the probes");
  AddConfigArgs(*sub, args->config);
  sub->add_option("--bed,-b", args->bed, "Bed file made by 'seedbed bed'")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  sub->add_option("--speed,-s", args->speed, "Forward speed v [m/s]")->capture_default_str();
  sub->add_option("--depth,-d", args->depth, "Compaction depth h below the initial surface [mm]")
      ->capture_default_str();
  sub->add_option("--out,-o", args->out, "Output HDF5 file")->capture_default_str();
  sub->add_flag("--resume", args->resume, "Continue an interrupted pass from its checkpoint");
  sub->add_option("--plot", args->plot,
                  "Draw Fn(t) with the contact window (Fig. 6) and Fp(t) (Fig. 8) into DIR");
  AddThreadsOption(*sub, args->threads);
  sub->callback([args] {
    ApplyThreads(args->threads);
    Config root = Config::LoadFile(args->config.path, args->config.overrides);
    const scenario::CompactionResult r =
        scenario::RunCompaction(root, args->bed, args->speed, args->depth, args->out, args->resume);
    if (r.stopped) return;  // the checkpoint to resume from is all it wrote
    PrintResult("compact: " + r.Describe());
    std::printf("output: %s\n", args->out.c_str());
    if (!args->plot.empty() && !scenario::RunContext::Interrupted()) {
      for (const auto& png : scenario::PlotPass(args->out, args->plot)) log::Info("wrote ", png);
    }
  });
}

}  // namespace seedbed::cli
