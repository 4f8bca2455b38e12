#include "calibration/fit/sweep_fit.h"

#include <algorithm>
#include <map>
#include <utility>

#include "seedbed/core/error.h"
#include "seedbed/core/log.h"

namespace seedbed::calibration {

const char* FamilyKeyName(std::string_view family) {
  if (family == "fn0_vs_depth" || family == "sc_vs_depth") return "speed_mps";
  if (family == "fn0_vs_speed") return "depth_mm";
  Fail("unknown fit family '", family, "' (expected fn0_vs_depth, sc_vs_depth or fn0_vs_speed)");
}

const std::vector<KeyedFit>& SweepFit::Family(std::string_view name) const {
  if (name == "fn0_vs_depth") return fn0_vs_depth;
  if (name == "sc_vs_depth") return sc_vs_depth;
  if (name == "fn0_vs_speed") return fn0_vs_speed;
  Fail("unknown fit family '", name, "' (expected fn0_vs_depth, sc_vs_depth or fn0_vs_speed)");
}

std::vector<KeyedFit>& SweepFit::Family(std::string_view name) {
  return const_cast<std::vector<KeyedFit>&>(std::as_const(*this).Family(name));
}

ResponseSurface SweepFit::Surface() const {
  if (fn0_vs_depth.empty() || sc_vs_depth.empty()) {
    Fail(input, ": a response surface needs Fn0(h) and SC(h) fits at one speed at least (have ",
         fn0_vs_depth.size(), " and ", sc_vs_depth.size(), ")");
  }
  auto curves = [](const std::vector<KeyedFit>& family) {
    std::vector<ExponentialCurve> out;
    for (const auto& k : family) out.push_back({k.key, k.fit.Param("a"), k.fit.Param("b")});
    return out;
  };
  return ResponseSurface(curves(fn0_vs_depth), curves(sc_vs_depth));
}

namespace {

// Row indices grouped by exactly equal value, in ascending order of the value.
std::map<double, std::vector<std::size_t>> GroupBy(const std::vector<double>& values) {
  std::map<double, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < values.size(); ++i) groups[values[i]].push_back(i);
  return groups;
}

CurveData Select(const std::vector<std::size_t>& rows, const std::vector<double>& x,
                 const std::vector<double>& y, const std::vector<double>& sigma, const char* x_name,
                 const char* y_name) {
  CurveData d;
  d.x_name = x_name;
  d.y_name = y_name;
  for (std::size_t i : rows) {
    d.x.push_back(x[i]);
    d.y.push_back(y[i]);
    if (!sigma.empty()) d.sigma.push_back(sigma[i]);
  }
  return d;
}

}  // namespace

SweepFit FitSweep(const Sweep& sweep, const FitOptions& options) {
  ValidateSweep(sweep);
  SweepFit out;
  out.input = sweep.origin;
  out.n_rows = static_cast<int>(sweep.Size());
  out.options = options;

  // Runs `fit` on `data` unless it has too few points, in which case the group is skipped.
  auto attempt = [&](const char* family, double key, CurveModel model, const CurveData& data,
                     const std::string& label, auto fit) -> std::optional<CurveFit> {
    if (auto why = TooFewPoints(model, data)) {
      log::Warning(sweep.origin, ": ", label, " skipped: too few points: ", *why);
      out.skipped.push_back({family, key, StrCat("too few points: ", *why)});
      return std::nullopt;
    }
    return fit(data, label);
  };
  // SC is the noisy measurement (a few probes per pass): an SC relation its data do not
  // determine (no curvature, SC already saturated at the smallest depth, a best fit on a bound)
  // is skipped with the reason instead of failing the other fits.
  auto or_skip = [&](const char* family, double key, auto fit) {
    return [&, family, key, fit](const CurveData& d,
                                 const std::string& label) -> std::optional<CurveFit> {
      try {
        return fit(d, label);
      } catch (const Error& e) {
        log::Warning(sweep.origin, ": ", label, " skipped: ", e.what());
        out.skipped.push_back({family, key, e.what()});
        return std::nullopt;
      }
    };
  };

  for (const auto& [speed, rows] : GroupBy(sweep.speed_mps)) {
    const std::string at = StrCat(" at v = ", speed, " m/s");
    CurveData fn0 = Select(rows, sweep.depth_mm, sweep.fn0_N, sweep.fn0_std_N, "depth_mm", "Fn0_N");
    CurveData sc =
        Select(rows, sweep.depth_mm, sweep.sc_kPa, sweep.sc_std_kPa, "depth_mm", "SC_kPa");
    auto exp_fit = [&](ExponentialSign sign) {
      return [&, sign](const CurveData& d, const std::string& label) {
        return FitExponential(d, sign, label, options);
      };
    };
    if (auto f = attempt("fn0_vs_depth", speed, CurveModel::kExponential, fn0, "Fn0(h)" + at,
                         exp_fit(ExponentialSign::kPositive))) {
      out.fn0_vs_depth.push_back({speed, std::move(*f)});
    }
    if (auto f = attempt("sc_vs_depth", speed, CurveModel::kExponential, sc, "SC(h)" + at,
                         or_skip("sc_vs_depth", speed, exp_fit(ExponentialSign::kNegative)))) {
      out.sc_vs_depth.push_back({speed, std::move(*f)});
    }
  }

  auto linear_fit = [&](const CurveData& d, const std::string& label) {
    return FitLinear(d, label, options);
  };
  for (const auto& [depth, rows] : GroupBy(sweep.depth_mm)) {
    if (depth <= 0) continue;  // the roller only touches the surface: Fn0 is 0 at every speed
    CurveData fn0 =
        Select(rows, sweep.speed_mps, sweep.fn0_N, sweep.fn0_std_N, "speed_mps", "Fn0_N");
    if (auto f = attempt("fn0_vs_speed", depth, CurveModel::kLinear, fn0,
                         StrCat("Fn0(v) at h = ", depth, " mm"), linear_fit)) {
      out.fn0_vs_speed.push_back({depth, std::move(*f)});
    }
  }

  std::vector<std::size_t> all(sweep.Size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  CurveData sc_fn0 = Select(all, sweep.fn0_N, sweep.sc_kPa, sweep.sc_std_kPa, "Fn0_N", "SC_kPa");
  // SC(Fn0) pools every point of the sweep, and its three parameters need curvature the noisy SC
  // of a small sweep may not show.
  out.sc_vs_fn0 =
      attempt("sc_vs_fn0", 0, CurveModel::kPower, sc_fn0, "SC(Fn0), all speeds",
              or_skip("sc_vs_fn0", 0, [&](const CurveData& d, const std::string& label) {
                return FitPower(d, label, options);
              }));

  if (out.fn0_vs_depth.empty() && out.sc_vs_depth.empty() && out.fn0_vs_speed.empty() &&
      !out.sc_vs_fn0) {
    Fail(sweep.origin, ": nothing could be fitted (", out.skipped.size(),
         " groups, each with too few points; the first: ", out.skipped.front().reason, ")");
  }
  return out;
}

}  // namespace seedbed::calibration
