// seedbed fit: the paper's regressions on a sweep (docs/fit.md).
//   seedbed fit INPUT --out fit.json [--plot DIR] [--h5 FILE] [--check REFERENCE.json]
// INPUT is a sweep HDF5 file (/results/...) or a CSV (speed_mps,depth_mm,Fn0_N,SC_kPa[,...]).
// Prints one line per fit on stdout; --check prints the regression report and fails (exit 2)
// when a curve is outside the tolerance.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "calibration/fit/compare.h"
#include "calibration/fit/fit_io.h"
#include "calibration/fit/plot.h"
#include "calibration/fit/sweep.h"
#include "calibration/fit/sweep_fit.h"
#include "seedbed/core/error.h"
#include "seedbed/core/log.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {

struct FitArgs {
  std::string input, out, plot_dir, h5, check;
  std::string error_model = "constant";
  std::string sigma_mode = "absolute";
  calibration::RegressionTolerance tolerance;
};

void PrintFit(const calibration::CurveFit& f) {
  const auto names = calibration::ParamNames(f.model);
  std::string line = f.label;
  line.resize(std::max<std::size_t>(line.size() + 2, 26), ' ');
  for (std::size_t j = 0; j < names.size(); ++j) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s = %.6g ± %.3g   ", names[j].c_str(), f.params[j],
                  f.std_errors[j]);
    line += buf;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "R² = %.4f  n = %d", f.r_squared, f.n_points);
  std::printf("%s%s\n", line.c_str(), buf);
}

void Run(const FitArgs& args) {
  calibration::FitOptions options;
  options.error_model = calibration::ErrorModelFromName(args.error_model);
  options.sigma_mode = calibration::SigmaModeFromName(args.sigma_mode);
  const calibration::Sweep sweep = calibration::ReadSweep(args.input);
  log::Info("fit: ", sweep.Size(), " runs from ", args.input);
  const calibration::SweepFit fit = calibration::FitSweep(sweep, options);

  for (const char* family : calibration::kKeyedFamilies) {
    for (const auto& k : fit.Family(family)) PrintFit(k.fit);
  }
  if (fit.sc_vs_fn0) PrintFit(*fit.sc_vs_fn0);
  for (const auto& s : fit.skipped) {
    std::printf("skipped %s: %s\n", s.family.c_str(), s.reason.c_str());
  }

  calibration::WriteFitJson(fit, args.out);
  log::Info("fit: wrote ", args.out);
  if (!args.h5.empty()) {
    calibration::WriteFitH5(fit, args.h5);
    log::Info("fit: wrote /fit in ", args.h5);
  }
  if (!args.plot_dir.empty()) {
    for (const auto& png : calibration::PlotSweepFit(sweep, fit, args.plot_dir)) {
      log::Info("fit: wrote ", png);
    }
  }
  if (!args.check.empty()) {
    const auto reference = calibration::ReadFitJson(args.check);
    const auto comparison = calibration::CompareSweepFits(reference, fit, args.tolerance);
    std::printf("\n%s", comparison.report.c_str());
    if (!comparison.ok) {
      Fail("fit: ", comparison.failures, " of ", comparison.curves,
           " curves differ from the reference ", args.check,
           " beyond the tolerance (report above)");
    }
  }
}

}  // namespace

void AddFitCommand(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "fit", "Fit the paper's curves (Fn0(h), SC(h), Fn0(v), SC(Fn0)) to a sweep with Ceres");
  auto args = std::make_shared<FitArgs>();
  sub->add_option("input", args->input,
                  "Sweep: HDF5 file with /results/{speed_mps,depth_mm,Fn0_N,SC_kPa} or CSV with "
                  "those columns (optional SC_std_kPa, Fn0_std_N as sigma)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out,-o", args->out, "Write the fits here (JSON, schema seedbed.fit/1)")
      ->required();
  sub->add_option("--h5", args->h5,
                  "Also write the group /fit into this HDF5 file (created, or the /fit of an "
                  "existing file such as the input sweep replaced)");
  sub->add_option("--plot", args->plot_dir,
                  "Draw fn0_vs_depth.png, sc_vs_depth.png, fn0_vs_speed.png, sc_vs_fn0.png here");
  sub->add_option("--error-model", args->error_model,
                  "Scatter of points without sigma: constant (ordinary least squares) or "
                  "proportional (to the value)")
      ->check(CLI::IsMember({"constant", "proportional"}))
      ->capture_default_str();
  sub->add_option("--sigma-mode", args->sigma_mode,
                  "SC_std_kPa / Fn0_std_N as absolute 1-sigma uncertainties, or relative weights")
      ->check(CLI::IsMember({"absolute", "relative"}))
      ->capture_default_str();
  sub->add_option("--check", args->check,
                  "Compare with a reference fit.json and fail if a curve is outside the tolerance")
      ->check(CLI::ExistingFile);
  sub->add_option("--coeff-se", args->tolerance.coeff_se,
                  "--check: coefficients within this many of the reference's standard errors")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--curve-rel", args->tolerance.curve_rel,
                  "--check: curve values within this fraction of the reference value")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--curve-floor", args->tolerance.curve_floor,
                  "--check: plus this fraction of the curve's largest value")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->callback([args] { Run(*args); });
}

}  // namespace seedbed::cli
