// seedbed fuzzy-eval: the controller's fuzzy inference on given normalised inputs, and its
// exports (docs/control.md).
//   seedbed fuzzy-eval CONFIG --in points.csv      prints e_N,ec_N,h,label per row
//   seedbed fuzzy-eval CONFIG --fll c.fll --fis c.fis
#include <cstdio>
#include <fstream>
#include <memory>

#include "experiments/control/fis_export.h"
#include "experiments/control/fuzzy_controller.h"
#include "seedbed/core/config.h"
#include "seedbed/io/atomic_file.h"
#include "seedbed/io/csv.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {

struct FuzzyEvalArgs {
  ConfigArgs config;
  std::string in, fll, fis;
};

void WriteText(const std::string& path, const std::string& text) {
  io::WriteFileAtomically(path, [&](const std::string& temp) {
    std::ofstream f(temp);
    f << text;
    f.close();
    if (!f) Fail("cannot write ", temp);
  });
}

void Run(const FuzzyEvalArgs& args) {
  if (args.in.empty() && args.fll.empty() && args.fis.empty()) {
    Fail("fuzzy-eval: nothing to do (give --in, --fll or --fis)");
  }
  Config root = Config::LoadFile(args.config.path, args.config.overrides);
  // Only controller.fuzzy matters here; the rest of a control config is accepted as it is.
  auto mark = [](const Config& parent, const std::string& key) {
    const YAML::Node node = parent.Node()[key];
    if (node.IsMap()) {
      parent.Child(key).MarkUsed();
    } else if (node.IsSequence()) {
      parent.List(key).MarkUsed();
    } else {
      parent.Get<std::string>(key, "");
    }
  };
  for (const auto& key : root.Keys()) {
    if (key != "controller") mark(root, key);
  }
  Config ctrl = root.ChildOrEmpty("controller");
  for (const auto& key : ctrl.Keys()) {
    if (key != "fuzzy" && key != "sample_period_s") mark(ctrl, key);
  }
  const auto options = experiments::FuzzyOptions::FromConfig(
      ctrl.ChildOrEmpty("fuzzy"), ctrl.Positive("sample_period_s", 0.025));
  root.CheckAllUsed();

  if (!args.fll.empty()) WriteText(args.fll, experiments::ExportFll(options));
  if (!args.fis.empty()) WriteText(args.fis, experiments::ExportFis(options));
  if (args.in.empty()) return;

  io::CsvOptions csv;
  csv.required = {"e_N", "ec_N"};
  const io::CsvTable table = io::ReadCsv(args.in, csv);
  const auto& e = table.Numbers("e_N");
  const auto& ec = table.Numbers("ec_N");
  const experiments::FuzzyInference inference(options.rules);
  std::printf("e_N,ec_N,h,label\n");
  for (std::size_t i = 0; i < table.Rows(); ++i) {
    const auto r = inference.Evaluate(e[i], ec[i]);
    std::printf("%s,%s,%s,%s\n", io::FormatDouble(e[i]).c_str(), io::FormatDouble(ec[i]).c_str(),
                io::FormatDouble(r.value).c_str(),
                std::string(experiments::LabelName(r.label)).c_str());
  }
}

}  // namespace

void AddFuzzyEvalCommand(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "fuzzy-eval", "Evaluate the controller's fuzzy inference on normalised (e_N, ec_N) points");
  auto args = std::make_shared<FuzzyEvalArgs>();
  AddConfigArgs(*sub, args->config);
  sub->add_option("--in", args->in, "CSV with columns e_N,ec_N (normalised inputs)")
      ->check(CLI::ExistingFile);
  sub->add_option("--fll", args->fll, "Write the fuzzylite export (.fll) here");
  sub->add_option("--fis", args->fis, "Write the MATLAB export (.fis) here");
  sub->callback([args] { Run(*args); });
}

}  // namespace seedbed::cli
