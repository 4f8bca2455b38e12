#include "seedbed/scenario/plots.h"

#include <filesystem>
#include <span>

#include "seedbed/core/error.h"
#include "seedbed/core/process.h"
#include "seedbed/io/h5.h"

namespace seedbed::scenario {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> Run(const std::string& script, const std::string& input,
                             const std::string& out_dir, std::span<const char* const> figures) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) {
    Fail("--plot ", out_dir, ": cannot create the directory (", ec.message(), ")");
  }
  const std::string output = RunPythonScript(ScriptPath(script), {input, out_dir}, "--plot");
  std::vector<std::string> pngs;
  for (const char* name : figures) {
    const std::string png = (fs::path(out_dir) / name).string();
    if (!fs::exists(png)) {
      Fail("--plot: ", script, " exited normally but did not write ", png,
           output.empty() ? std::string() : ":\n" + output);
    }
    pngs.push_back(png);
  }
  return pngs;
}

}  // namespace

std::vector<std::string> PlotPass(const std::string& pass_h5, const std::string& out_dir) {
  {
    const io::H5File f = io::H5File::OpenRead(pass_h5);
    if (!f.IsGroup("compaction")) {
      Fail(pass_h5, ": no /compaction group (not a finished `seedbed compact` pass)");
    }
  }
  return Run("plot_pass.py", pass_h5, out_dir, kPassFigures);
}

std::vector<std::string> PlotSweep(const std::string& sweep_h5, const std::string& out_dir) {
  {
    const io::H5File f = io::H5File::OpenRead(sweep_h5);
    if (!f.IsGroup("results")) Fail(sweep_h5, ": no /results group (not a `seedbed sweep` file)");
    if (f.OpenGroup("results").ReadVector<double>("Fn0_N").empty()) {
      Fail(sweep_h5, ": the sweep has no finished points to plot");
    }
  }
  return Run("plot_sweep.py", sweep_h5, out_dir, kSweepFigures);
}

}  // namespace seedbed::scenario
