#include "calibration/fit/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "seedbed/core/error.h"

namespace seedbed::calibration {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string Pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

bool SameKey(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// Compares one curve; appends its block to `out` and returns whether it passed.
bool CompareCurve(const CurveFit& ref, const CurveFit& cur, const RegressionTolerance& tol,
                  std::string& out) {
  std::string body;
  bool ok = true;
  if (ref.model != cur.model) {
    body += StrCat("         model: reference ", ModelName(ref.model), ", current ",
                   ModelName(cur.model), "  <-- differs\n");
    ok = false;
  } else {
    body += "         " + Pad("param", 8) + Pad("reference (se)", 28) + Pad("current (se)", 28) +
            "diff/se_ref\n";
    const auto names = ParamNames(ref.model);
    for (std::size_t j = 0; j < names.size(); ++j) {
      const double z = std::abs(cur.params[j] - ref.params[j]) / ref.std_errors[j];
      const bool bad = !(z <= tol.coeff_se);
      ok = ok && !bad;
      body += "         " + Pad(names[j], 8) +
              Pad(Num(ref.params[j]) + " (" + Num(ref.std_errors[j]) + ")", 28) +
              Pad(Num(cur.params[j]) + " (" + Num(cur.std_errors[j]) + ")", 28) + Num(z) +
              (bad ? StrCat("  <-- beyond ", tol.coeff_se, " se") : "") + "\n";
    }
    const double lo = *std::min_element(ref.data.x.begin(), ref.data.x.end());
    const double hi = *std::max_element(ref.data.x.begin(), ref.data.x.end());
    std::vector<double> xs;
    double scale = 0;
    for (int k = 0; k < tol.curve_points; ++k) {
      xs.push_back(lo + (hi - lo) * k / (tol.curve_points - 1));
      scale = std::max(scale, std::abs(ref(xs.back())));
    }
    body += "         " + Pad(ref.data.x_name, 12) + Pad("reference", 14) + Pad("current", 14) +
            "diff\n";
    for (double x : xs) {
      const double r = ref(x), c = cur(x);
      const double allowed = tol.curve_rel * std::abs(r) + tol.curve_floor * scale;
      const bool bad = !(std::abs(c - r) <= allowed);
      ok = ok && !bad;
      body += "         " + Pad(Num(x), 12) + Pad(Num(r), 14) + Pad(Num(c), 14) + Num(c - r) +
              (bad ? StrCat("  <-- beyond +-", Num(allowed)) : "") + "\n";
    }
  }
  out += StrCat(ok ? "[ok]   " : "[FAIL] ", ref.label, "   (",
                Formula(ref.model, ref.data.x_name, ref.data.y_name), ")\n", body);
  return ok;
}

}  // namespace

FitComparison CompareSweepFits(const SweepFit& reference, const SweepFit& current,
                               const RegressionTolerance& tol) {
  if (!(tol.coeff_se >= 0) || !(tol.curve_rel >= 0) || !(tol.curve_floor >= 0)) {
    Fail("regression tolerance: coeff_se, curve_rel and curve_floor must be >= 0 (got ",
         tol.coeff_se, ", ", tol.curve_rel, ", ", tol.curve_floor, ")");
  }
  if (tol.curve_points < 2) {
    Fail("regression tolerance: curve_points = ", tol.curve_points, ": must be >= 2");
  }
  FitComparison result;
  std::string& out = result.report;
  out += StrCat("fit regression: reference ", reference.input, " vs current ", current.input,
                "\ntolerance: coefficients within ", tol.coeff_se,
                " standard errors of the reference; curves within ", tol.curve_rel * 100, " % + ",
                tol.curve_floor * 100, " % of the curve's largest value, at ", tol.curve_points,
                " points\n\n");
  auto fail_group = [&](const std::string& what) {
    out += "[FAIL] " + what + "\n";
    ++result.failures;
  };
  for (const char* family : kKeyedFamilies) {
    const auto& ref = reference.Family(family);
    const auto& cur = current.Family(family);
    const char* key = FamilyKeyName(family);
    for (const auto& r : ref) {
      auto it = std::find_if(cur.begin(), cur.end(),
                             [&](const KeyedFit& c) { return SameKey(c.key, r.key); });
      if (it == cur.end()) {
        fail_group(StrCat(r.fit.label, ": in the reference, missing from the current fit"));
        continue;
      }
      ++result.curves;
      if (!CompareCurve(r.fit, it->fit, tol, out)) ++result.failures;
    }
    for (const auto& c : cur) {
      if (std::none_of(ref.begin(), ref.end(),
                       [&](const KeyedFit& r) { return SameKey(c.key, r.key); })) {
        fail_group(StrCat(c.fit.label, ": new in the current fit (", family, " ", key, " = ", c.key,
                          " is not in the reference)"));
      }
    }
  }
  if (reference.sc_vs_fn0 && current.sc_vs_fn0) {
    ++result.curves;
    if (!CompareCurve(*reference.sc_vs_fn0, *current.sc_vs_fn0, tol, out)) ++result.failures;
  } else if (reference.sc_vs_fn0) {
    fail_group("SC(Fn0): in the reference, missing from the current fit");
  } else if (current.sc_vs_fn0) {
    fail_group("SC(Fn0): new in the current fit, not in the reference");
  }
  result.ok = result.failures == 0;
  out += StrCat("\n", result.curves, " curves compared, ", result.failures, " failed\n");
  return result;
}

}  // namespace seedbed::calibration
