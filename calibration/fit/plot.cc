#include "calibration/fit/plot.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "calibration/fit/response_surface.h"
#include "seedbed/core/error.h"
#include "seedbed/io/atomic_file.h"

namespace seedbed::calibration {

using nlohmann::json;

std::string PlotScript() { return ScriptPath("plot_fit.py"); }

namespace {

constexpr int kCurvePoints = 121;
constexpr double kPaperSpeeds[] = {0.6, 1.0, 1.4};

std::vector<double> Grid(double lo, double hi) {
  std::vector<double> x(kCurvePoints);
  for (int i = 0; i < kCurvePoints; ++i) x[i] = lo + (hi - lo) * i / (kCurvePoints - 1);
  return x;
}

// How the paper's curve at this speed was obtained.
std::string PaperLabel(double speed) {
  for (double v : kPaperSpeeds) {
    if (std::abs(v - speed) < 1e-9) return "paper";
  }
  if (speed < kPaperSpeeds[0] || speed > kPaperSpeeds[2]) return "paper (extrapolated in v)";
  return "paper (interpolated in v)";
}

std::string FitText(const CurveFit& f) {
  const auto names = ParamNames(f.model);
  std::string text;
  for (std::size_t j = 0; j < names.size(); ++j) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s = %.5g ± %.2g\n", names[j].c_str(), f.params[j],
                  f.std_errors[j]);
    text += buf;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "R² = %.4f, n = %d", f.r_squared, f.n_points);
  return text + buf;
}

json Points(const std::string& label, const CurveData& d) {
  json p = {{"label", label}, {"x", d.x}, {"y", d.y}};
  if (!d.sigma.empty()) p["sigma"] = d.sigma;
  return p;
}

// The fitted curve over [lo, hi] with its 2-standard-error band.
void AddFit(json& panel, const CurveFit& f, double lo, double hi) {
  const auto x = Grid(lo, hi);
  std::vector<double> y, band_lo, band_hi;
  for (double xi : x) {
    const double v = f(xi), se = f.StdErrorAt(xi);
    y.push_back(v);
    band_lo.push_back(v - 2 * se);
    band_hi.push_back(v + 2 * se);
  }
  panel["curves"].push_back({{"label", "fit"}, {"style", "fit"}, {"x", x}, {"y", y}});
  panel["band"] = {{"label", "fit ± 2 se"}, {"x", x}, {"lo", band_lo}, {"hi", band_hi}};
  panel["fit_text"] = FitText(f);
  panel["residuals"] = {{"x", f.data.x}, {"y", f.residuals}};
}

double MaxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double MinOf(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

json DepthFigure(const std::vector<KeyedFit>& family, bool fn0, const ResponseSurface& paper) {
  json fig = {{"layout", "panels"},
              {"x_label", "compaction depth h (mm)"},
              {"y_label", fn0 ? "Fn0 (N)" : "SC (kPa)"},
              {"title", fn0 ? "Fn0 against depth, per speed" : "SC against depth, per speed"},
              {"panels", json::array()}};
  for (const auto& k : family) {
    json panel = {{"title", k.fit.label}, {"curves", json::array()}};
    panel["points"] = json::array({Points("data", k.fit.data)});
    const double hi = std::max(120.0, MaxOf(k.fit.data.x));
    AddFit(panel, k.fit, 0, hi);
    const auto x = Grid(0, hi);
    std::vector<double> y;
    for (double h : x) y.push_back(fn0 ? paper.Fn0_N(h, k.key) : paper.SC_kPa(h, k.key));
    panel["curves"].push_back(
        {{"label", PaperLabel(k.key)}, {"style", "paper"}, {"x", x}, {"y", y}});
    fig["panels"].push_back(panel);
  }
  return fig;
}

json SpeedFigure(const std::vector<KeyedFit>& family, const ResponseSurface& paper) {
  json fig = {{"layout", "overlay"},
              {"x_label", "forward speed v (m/s)"},
              {"y_label", "Fn0 (N)"},
              {"title", "Fn0 against speed, per depth (paper: dashed, through 0.6/1.0/1.4 m/s)"},
              {"panels", json::array()}};
  for (const auto& k : family) {
    json panel = {{"title", StrCat("h = ", k.key, " mm")}, {"curves", json::array()}};
    panel["points"] = json::array({Points(StrCat("h = ", k.key, " mm"), k.fit.data)});
    const double lo = std::min(0.4, MinOf(k.fit.data.x)), hi = std::max(1.4, MaxOf(k.fit.data.x));
    AddFit(panel, k.fit, lo, hi);
    const auto x = Grid(lo, hi);
    std::vector<double> y;
    for (double v : x) y.push_back(paper.Fn0_N(k.key, v));
    panel["curves"].push_back({{"label", "paper"}, {"style", "paper"}, {"x", x}, {"y", y}});
    fig["panels"].push_back(panel);
  }
  return fig;
}

json Fn0Figure(const Sweep& sweep, const CurveFit& f, const ResponseSurface& paper) {
  json fig = {{"layout", "panels"},
              {"x_label", "Fn0 (N)"},
              {"y_label", "SC (kPa)"},
              {"title", "SC against Fn0"},
              {"panels", json::array()}};
  json panel = {{"title", f.label}, {"curves", json::array()}, {"points", json::array()}};
  std::vector<double> speeds = sweep.speed_mps;
  std::sort(speeds.begin(), speeds.end());
  speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());
  for (double v : speeds) {
    CurveData d;
    for (std::size_t i = 0; i < sweep.Size(); ++i) {
      if (sweep.speed_mps[i] != v) continue;
      d.x.push_back(sweep.fn0_N[i]);
      d.y.push_back(sweep.sc_kPa[i]);
      if (!sweep.sc_std_kPa.empty()) d.sigma.push_back(sweep.sc_std_kPa[i]);
    }
    panel["points"].push_back(Points(StrCat("data, v = ", v, " m/s"), d));
  }
  AddFit(panel, f, std::min(0.0, MinOf(f.data.x)), MaxOf(f.data.x));
  for (double v : kPaperSpeeds) {
    std::vector<double> x, y;
    for (double h : Grid(0, 120)) x.push_back(paper.Fn0_N(h, v)), y.push_back(paper.SC_kPa(h, v));
    panel["curves"].push_back(
        {{"label", StrCat("paper, v = ", v, " m/s")}, {"style", "paper"}, {"x", x}, {"y", y}});
  }
  fig["panels"].push_back(panel);
  return fig;
}

}  // namespace

std::string PlotDataJson(const Sweep& sweep, const SweepFit& fit) {
  const ResponseSurface paper = ResponseSurface::Paper();
  json figures = json::object();
  if (!fit.fn0_vs_depth.empty())
    figures["fn0_vs_depth"] = DepthFigure(fit.fn0_vs_depth, true, paper);
  if (!fit.sc_vs_depth.empty()) figures["sc_vs_depth"] = DepthFigure(fit.sc_vs_depth, false, paper);
  if (!fit.fn0_vs_speed.empty()) figures["fn0_vs_speed"] = SpeedFigure(fit.fn0_vs_speed, paper);
  if (fit.sc_vs_fn0) figures["sc_vs_fn0"] = Fn0Figure(sweep, *fit.sc_vs_fn0, paper);
  json j = {{"input", fit.input}, {"figures", figures}};
  return j.dump(1) + "\n";
}

std::vector<std::string> PlotSweepFit(const Sweep& sweep, const SweepFit& fit,
                                      const std::string& out_dir, const PlotOptions& options) {
  const std::string& python = options.python;
  const std::string& script = options.script;
  if (access(python.c_str(), X_OK) != 0) {
    Fail("--plot: the Python interpreter ", python,
         " is missing or not executable (plots need Debian's python3 with matplotlib: apt-get "
         "install python3-matplotlib)");
  }
  if (!std::filesystem::exists(script)) Fail("--plot: the plot script ", script, " is missing");
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir)) {
    Fail("--plot ", out_dir, ": cannot create the directory (", ec.message(), ")");
  }
  const std::string data_path = (std::filesystem::path(out_dir) / "plot_data.json").string();
  const std::string text = PlotDataJson(sweep, fit);
  io::WriteFileAtomically(data_path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    out.close();
    if (!out) Fail(data_path, ": cannot write the plot data");
  });
  std::string output;
  const int status = RunProcess({python, script, data_path, out_dir}, output);
  if (status != 0) {
    Fail("--plot: ", script, " failed (exit status ", status, ") on ", data_path,
         output.empty() ? std::string() : ":\n" + output);
  }
  const std::pair<const char*, bool> figures[] = {{"fn0_vs_depth", !fit.fn0_vs_depth.empty()},
                                                  {"sc_vs_depth", !fit.sc_vs_depth.empty()},
                                                  {"fn0_vs_speed", !fit.fn0_vs_speed.empty()},
                                                  {"sc_vs_fn0", fit.sc_vs_fn0.has_value()}};
  std::vector<std::string> pngs;
  for (const auto& [name, present] : figures) {
    if (!present) continue;
    const auto png = std::filesystem::path(out_dir) / (std::string(name) + ".png");
    if (!std::filesystem::exists(png)) {
      Fail("--plot: ", script, " exited normally but did not write ", png.string(),
           output.empty() ? std::string() : ":\n" + output);
    }
    pngs.push_back(png.string());
  }
  return pngs;
}

}  // namespace seedbed::calibration
