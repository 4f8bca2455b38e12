// seedbed bed CONFIG --out bed.h5: a settled seedbed made by pluviation (scenario/bed.h).
#include <cstdio>

#include "seedbed/core/config.h"
#include "seedbed/scenario/bed.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {
struct BedArgs {
  ConfigArgs config;
  std::string out = "out/bed.h5";
  int threads = 0;
  bool resume = false;
};
}  // namespace

void AddBedCommand(CLI::App& app) {
  auto args = std::make_shared<BedArgs>();
  CLI::App* sub = app.add_subcommand(
      "bed", "Fill the soil bin with clods by pluviation and let them settle; save the bed");
  AddConfigArgs(*sub, args->config);
  sub->add_option("--out,-o", args->out, "Bed file to write (HDF5)")->capture_default_str();
  sub->add_flag("--resume", args->resume, "Continue an interrupted bed from its checkpoint");
  AddThreadsOption(*sub, args->threads);
  sub->callback([args] {
    ApplyThreads(args->threads);
    Config root = Config::LoadFile(args->config.path, args->config.overrides);
    const scenario::BedReport r = scenario::MakeBed(root, args->out, args->resume);
    if (r.stopped) return;  // MakeBed said how to resume; there is no bed file yet
    PrintResult("bed: " + r.Describe());
    std::printf("output: %s\n", args->out.c_str());
  });
}

}  // namespace seedbed::cli
