// seedbed: the command-line program. Exit codes: 0 success, 1 usage error, 2 bad input
// (seedbed::Error), 3 internal error.
#include <omp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include "seedbed/core/error.h"
#include "seedbed/core/log.h"
#include "seedbed/core/version.h"
#include "seedbed/scenario/run_context.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

void AddConfigArgs(CLI::App& sub, ConfigArgs& args, bool required) {
  auto* opt = sub.add_option("config", args.path, "YAML config file")->check(CLI::ExistingFile);
  if (required) opt->required();
  sub.add_option("--set", args.overrides, "Override a config value: --set key.path=value")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

void AddThreadsOption(CLI::App& sub, int& threads) {
  sub.add_option("--threads,-j", threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
}

void ApplyThreads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

namespace {

bool SameFile(int a, int b) {
  struct stat sa {};
  struct stat sb {};
  return ::fstat(a, &sa) == 0 && ::fstat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

}  // namespace

void PrintResult(const std::string& line) {
  if (log::GetLevel() >= log::Level::kInfo && SameFile(STDOUT_FILENO, STDERR_FILENO)) return;
  std::printf("%s\n", line.c_str());
}

}  // namespace seedbed::cli

int main(int argc, char** argv) {
  seedbed::scenario::RecordBaselineRss();
  CLI::App app{"seedbed: discrete-element simulation of seedbed compaction"};
  app.set_version_flag("--version", std::string("seedbed ") + seedbed::kVersion);
  bool quiet = false, verbose = false;
  app.add_flag("--quiet,-q", quiet, "Only print errors");
  app.add_flag("--verbose,-v", verbose, "Print debug messages");
  app.require_subcommand(1);
  seedbed::cli::AddControlCommand(app);
  seedbed::cli::AddFuzzyEvalCommand(app);
  seedbed::cli::AddFitCommand(app);
  seedbed::cli::AddRunCommand(app);
  seedbed::cli::AddBedCommand(app);
  seedbed::cli::AddCompactCommand(app);
  seedbed::cli::AddCalibrateCommand(app);
  seedbed::cli::AddSweepCommand(app);
  seedbed::cli::AddContactCommand(app);
  app.parse_complete_callback([&] {
    using seedbed::log::Level;
    seedbed::log::SetLevel(quiet ? Level::kError : verbose ? Level::kDebug : Level::kInfo);
  });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const seedbed::Error& e) {
    seedbed::log::Write(seedbed::log::Level::kError, e.what());
    return 2;
  } catch (const seedbed::InternalError& e) {
    seedbed::log::Write(seedbed::log::Level::kError, std::string("internal error: ") + e.what());
    return 3;
  }
  return 0;
}
