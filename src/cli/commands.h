// Subcommands of `seedbed`. Each lives in its own cmd_<name>.cc and adds itself to the app.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace seedbed::cli {

// Options every config-driven subcommand takes: the YAML file and --set overrides.
struct ConfigArgs {
  std::string path;
  std::vector<std::string> overrides;
};
// Adds CONFIG (positional, required unless `required` is false) and --set key.path=value.
void AddConfigArgs(CLI::App& sub, ConfigArgs& args, bool required = true);
// Adds --threads N (default: all cores) and applies it before the command runs.
void AddThreadsOption(CLI::App& sub, int& threads);
// Sets the OpenMP thread count (0 = leave the default).
void ApplyThreads(int threads);
// Prints a command's result line on stdout, where scripts read it. The library has already
// logged the same line to stderr; when stdout and stderr are one file (a terminal, `>log 2>&1`,
// a sweep worker's log) and info messages are shown, the line is not printed a second time.
void PrintResult(const std::string& line);

void AddControlCommand(CLI::App& app);
void AddFuzzyEvalCommand(CLI::App& app);
void AddFitCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddBedCommand(CLI::App& app);
void AddCompactCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);

void AddContactCommand(CLI::App& app);

}  // namespace seedbed::cli
