#include "experiments/control/run_output.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "seedbed/core/error.h"
#include "seedbed/core/log.h"
#include "seedbed/core/version.h"
#include "seedbed/io/h5.h"

extern char** environ;

namespace seedbed::experiments {

namespace {

void WriteMetrics(io::Group& g, const Metrics& m) {
  g.SetAttribute("sc_mean_kPa", m.sc_mean_kPa);
  g.SetAttribute("sc_std_kPa", m.sc_std_kPa);
  g.SetAttribute("sc_cv_percent", m.sc_cv_percent);
  g.SetAttribute("contact_time_s", m.contact_time_s);
  g.SetAttribute("within_band_fraction", m.within_band_fraction);
  g.SetAttribute("reach_time_s", m.reach_time_s);
  g.SetAttribute("within_band_after_reach_fraction", m.within_band_after_reach_fraction);
  g.SetAttribute("iae_Ns", m.iae_Ns);
  g.SetAttribute("force_mean_N", m.force_mean_N);
  g.SetAttribute("force_std_N", m.force_std_N);
  g.SetAttribute("rod_travel_mm", m.rod_travel_mm);
  g.SetAttribute("rod_reversals", m.rod_reversals);
  g.SetAttribute("moves", m.moves);
}

std::string FindPlotScript() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("SEEDBED_PLOT_SCRIPT")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/seedbed/plot_control.py";
    if (fs::exists(installed)) return installed.string();
  }
  const fs::path source = fs::path(SEEDBED_EXPERIMENTS_SOURCE_DIR) / "scripts/plot_control.py";
  if (fs::exists(source)) return source.string();
  Fail("cannot find plot_control.py (set SEEDBED_PLOT_SCRIPT)");
}

}  // namespace

void WriteRunsH5(const std::string& path, const std::vector<NamedRun>& runs,
                 const std::string& document_yaml) {
  io::WriteH5Atomically(path, [&](io::H5File& f) {
    f.SetAttribute("seedbed_version", kVersion);
    f.SetAttribute("command", "seedbed control");
    f.WriteString("config", document_yaml);
    for (const auto& named : runs) {
      const RunResult& r = named.run.result;
      io::Group g = f.CreateGroup("runs/" + r.options.name);
      g.SetAttribute("controller", r.controller);
      g.SetAttribute("plant", r.plant);
      g.SetAttribute("speed_mps", r.options.speed_mps);
      g.SetAttribute("track_length_m", r.options.track_length_m);
      g.SetAttribute("lead_in_m", r.options.lead_in_m);
      g.SetAttribute("seed", static_cast<std::int64_t>(r.options.seed));
      g.SetAttribute("sample_period_s", r.sample_period_s);
      g.SetAttribute("band_N", r.options.band_N);
      g.SetAttribute("initial_rod_mm", r.options.initial_rod_mm);
      g.WriteString("config", named.run.resolved_config);
      if (!named.controller_fll.empty()) g.WriteString("controller_fll", named.controller_fll);
      io::Group series = g.CreateGroup("series");
      WriteSeries(series, r.series);
      g.WriteVector("readings/position_m", r.reading_position_m);
      g.WriteVector("readings/compactness_kPa", r.reading_sc_kPa);
      io::Group metrics = g.CreateGroup("metrics");
      WriteMetrics(metrics, r.metrics);
      io::Group info = g.CreateGroup("plant_info");
      for (const auto& [key, value] : r.plant_info) info.SetAttribute(key, value);
    }
  });
}

void PlotRuns(const std::string& h5_path, const std::string& out_dir) {
  const std::string script = FindPlotScript();
  const char* env_python = std::getenv("SEEDBED_PYTHON");
  // Debian's interpreter: it has matplotlib, h5py and numpy (a python3 first on PATH may not).
  const std::string python = env_python ? env_python : "/usr/bin/python3";
  std::filesystem::create_directories(out_dir);
  std::vector<std::string> args = {python, script, h5_path, "--out", out_dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    Fail("cannot run ", python, " for the plots");
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    Fail(python, " ", script, " failed for ", h5_path);
  }
  log::Info("plots written to ", out_dir);
}

}  // namespace seedbed::experiments
