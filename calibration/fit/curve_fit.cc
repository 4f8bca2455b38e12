#include "calibration/fit/curve_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "seedbed/core/error.h"

namespace seedbed::calibration {

std::string_view ModelName(CurveModel model) {
  switch (model) {
    case CurveModel::kExponential:
      return "exponential";
    case CurveModel::kLinear:
      return "linear";
    case CurveModel::kPower:
      return "power";
  }
  SEEDBED_ASSERT(false);
}

CurveModel ModelFromName(std::string_view name) {
  for (CurveModel m : {CurveModel::kExponential, CurveModel::kLinear, CurveModel::kPower}) {
    if (ModelName(m) == name) return m;
  }
  Fail("unknown curve model '", name, "' (expected exponential, linear or power)");
}

int NumParams(CurveModel model) { return model == CurveModel::kPower ? 3 : 2; }

std::vector<std::string> ParamNames(CurveModel model) {
  switch (model) {
    case CurveModel::kExponential:
      return {"a", "b"};
    case CurveModel::kLinear:
      return {"c0", "c1"};
    case CurveModel::kPower:
      return {"A", "B", "C"};
  }
  SEEDBED_ASSERT(false);
}

std::string Formula(CurveModel model, std::string_view x_name, std::string_view y_name) {
  switch (model) {
    case CurveModel::kExponential:
      return StrCat(y_name, " = a * (exp(b * ", x_name, ") - 1)");
    case CurveModel::kLinear:
      return StrCat(y_name, " = c0 + c1 * ", x_name);
    case CurveModel::kPower:
      return StrCat(y_name, " = A * ((1 + ", x_name, " / B)^C - 1)");
  }
  SEEDBED_ASSERT(false);
}

std::string_view WeightingName(Weighting weighting) {
  switch (weighting) {
    case Weighting::kConstant:
      return "constant";
    case Weighting::kProportional:
      return "proportional";
    case Weighting::kSigmaAbsolute:
      return "sigma_absolute";
    case Weighting::kSigmaRelative:
      return "sigma_relative";
  }
  SEEDBED_ASSERT(false);
}

Weighting WeightingFromName(std::string_view name) {
  for (Weighting w : {Weighting::kConstant, Weighting::kProportional, Weighting::kSigmaAbsolute,
                      Weighting::kSigmaRelative}) {
    if (WeightingName(w) == name) return w;
  }
  Fail("unknown weighting '", name,
       "' (expected constant, proportional, sigma_absolute or sigma_relative)");
}

ErrorModel ErrorModelFromName(std::string_view name) {
  if (name == "constant") return ErrorModel::kConstant;
  if (name == "proportional") return ErrorModel::kProportional;
  Fail("unknown error model '", name, "' (expected constant or proportional)");
}

SigmaMode SigmaModeFromName(std::string_view name) {
  if (name == "absolute") return SigmaMode::kAbsolute;
  if (name == "relative") return SigmaMode::kRelative;
  Fail("unknown sigma mode '", name, "' (expected absolute or relative)");
}

namespace {

// The model functions, templated on the scalar so that Ceres differentiates them (ceres::Jet).
struct ExponentialForm {
  static constexpr int kParams = 2;
  template <class T>
  static T Eval(const T* p, double x) {
    using std::expm1;
    return p[0] * expm1(p[1] * x);
  }
};

struct LinearForm {
  static constexpr int kParams = 2;
  template <class T>
  static T Eval(const T* p, double x) {
    return p[0] + p[1] * x;
  }
};

// A ((1 + x/B)^C - 1) written as A expm1(C log1p(x/B)), accurate for small x/B.
struct PowerForm {
  static constexpr int kParams = 3;
  template <class T>
  static T Eval(const T* p, double x) {
    using std::expm1;
    using std::log1p;
    return p[0] * expm1(p[2] * log1p(x / p[1]));
  }
};

}  // namespace

double EvaluateModel(CurveModel model, const std::vector<double>& params, double x) {
  if (static_cast<int>(params.size()) != NumParams(model)) {
    Fail(ModelName(model), " curve: expected ", NumParams(model), " parameters, got ",
         params.size());
  }
  switch (model) {
    case CurveModel::kExponential:
      return ExponentialForm::Eval(params.data(), x);
    case CurveModel::kLinear:
      return LinearForm::Eval(params.data(), x);
    case CurveModel::kPower:
      return PowerForm::Eval(params.data(), x);
  }
  SEEDBED_ASSERT(false);
}

namespace {

std::size_t IndexOf(CurveModel model, std::string_view name) {
  auto names = ParamNames(model);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  Fail(ModelName(model), " curve has no parameter '", name, "'");
}

}  // namespace

double CurveFit::StdErrorAt(double x) const {
  const int p = NumParams(model);
  if (static_cast<int>(params.size()) != p || covariance.rows() != p || covariance.cols() != p) {
    Fail(label, ": a fit needs ", p, " parameters and a ", p, " x ", p, " covariance");
  }
  using Jet = ceres::Jet<double, 3>;
  Jet q[3];
  for (int j = 0; j < p; ++j) q[j] = Jet(params[j], j);
  Jet f;
  switch (model) {
    case CurveModel::kExponential:
      f = ExponentialForm::Eval(q, x);
      break;
    case CurveModel::kLinear:
      f = LinearForm::Eval(q, x);
      break;
    case CurveModel::kPower:
      f = PowerForm::Eval(q, x);
      break;
  }
  const Eigen::VectorXd g = f.v.head(p);
  return std::sqrt(std::max(0.0, g.dot(covariance * g)));
}

double CurveFit::Param(std::string_view name) const { return params.at(IndexOf(model, name)); }
double CurveFit::StdError(std::string_view name) const {
  return std_errors.at(IndexOf(model, name));
}

std::optional<std::string> TooFewPoints(CurveModel model, const CurveData& data) {
  const int p = NumParams(model);
  const int n = static_cast<int>(data.x.size());
  if (n < p + 1) {
    return StrCat(n, " point", n == 1 ? "" : "s", ", needs at least ", p + 1, " (parameters + 1)");
  }
  // x = 0 carries no information on the forms through the origin (f(0) = 0 for any parameters).
  const bool through_origin = model != CurveModel::kLinear;
  std::vector<double> xs;
  for (double x : data.x) {
    if (!(through_origin && x == 0)) xs.push_back(x);
  }
  std::sort(xs.begin(), xs.end());
  const int distinct = static_cast<int>(std::unique(xs.begin(), xs.end()) - xs.begin());
  if (distinct < p) {
    return StrCat(distinct, " distinct", through_origin ? " non-zero " : " ", data.x_name, " value",
                  distinct == 1 ? "" : "s", ", needs at least ", p);
  }
  return std::nullopt;
}

namespace {

// Weights 1/sigma^2 (all 1 when unweighted).
std::vector<double> Weights(const CurveData& d) {
  std::vector<double> w(d.x.size(), 1.0);
  for (std::size_t i = 0; i < d.sigma.size(); ++i) w[i] = 1.0 / (d.sigma[i] * d.sigma[i]);
  return w;
}

void CheckData(CurveModel model, const CurveData& d, std::string_view label) {
  if (d.y.size() != d.x.size()) {
    Fail(label, ": ", d.x.size(), " ", d.x_name, " values but ", d.y.size(), " ", d.y_name,
         " values");
  }
  if (!d.sigma.empty() && d.sigma.size() != d.x.size()) {
    Fail(label, ": ", d.x.size(), " points but ", d.sigma.size(), " sigma values");
  }
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    if (!std::isfinite(d.x[i])) Fail(label, ": ", d.x_name, " = ", d.x[i], " at point ", i);
    if (!std::isfinite(d.y[i])) {
      Fail(label, ": ", d.y_name, " = ", d.y[i], " at point ", i, " (", d.x_name, " = ", d.x[i],
           ")");
    }
    if (!d.sigma.empty() && !(std::isfinite(d.sigma[i]) && d.sigma[i] > 0)) {
      Fail(label, ": sigma of ", d.y_name, " = ", d.sigma[i], " at point ", i, " (", d.x_name,
           " = ", d.x[i], "): must be a finite number > 0");
    }
  }
  if (auto why = TooFewPoints(model, d)) Fail(label, ": too few points: ", *why);
  const auto w = Weights(d);
  double sw = 0, swy = 0;
  for (std::size_t i = 0; i < d.y.size(); ++i) sw += w[i], swy += w[i] * d.y[i];
  double sst = 0;
  for (std::size_t i = 0; i < d.y.size(); ++i) sst += w[i] * std::pow(d.y[i] - swy / sw, 2);
  if (!(sst > 0)) {
    Fail(label, ": all ", d.y_name, " values are equal (", d.y[0], "): there is no trend to fit");
  }
}

// Weighted least-squares slope of y on x (with intercept).
double TrendSlope(const CurveData& d) {
  const auto w = Weights(d);
  double sw = 0, sx = 0, sy = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) sw += w[i], sx += w[i] * d.x[i], sy += w[i] * d.y[i];
  const double mx = sx / sw, my = sy / sw;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    sxy += w[i] * (d.x[i] - mx) * (d.y[i] - my);
    sxx += w[i] * (d.x[i] - mx) * (d.x[i] - mx);
  }
  return sxy / sxx;
}

void RequireIncreasing(const CurveData& d, std::string_view label, std::string_view form) {
  const double slope = TrendSlope(d);
  if (!(slope > 0)) {
    Fail(label, ": ", d.y_name, " does not increase with ", d.x_name, " (least-squares slope ",
         slope, "); the form ", form, " only describes increasing data");
  }
}

// For fixed nonlinear parameters the model is y = k g(x): the best k in closed form and the
// weighted sum of squares it leaves. ok is false when g vanishes at every point.
struct LinearSolve {
  bool ok = false;
  double k = 0;
  double ssr = std::numeric_limits<double>::infinity();
};

LinearSolve SolveScale(const CurveData& d, const std::vector<double>& w,
                       const std::vector<double>& g) {
  double sgg = 0, sgy = 0;
  for (std::size_t i = 0; i < g.size(); ++i) sgg += w[i] * g[i] * g[i], sgy += w[i] * g[i] * d.y[i];
  LinearSolve s;
  if (!(sgg > 0) || !std::isfinite(sgg) || !std::isfinite(sgy)) return s;
  s.ok = true;
  s.k = sgy / sgg;
  s.ssr = 0;
  for (std::size_t i = 0; i < g.size(); ++i) s.ssr += w[i] * std::pow(d.y[i] - s.k * g[i], 2);
  return s;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double RootMeanSquare(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

std::string ParamList(const std::vector<std::string>& names, const std::vector<double>& values) {
  std::string out;
  for (std::size_t j = 0; j < names.size(); ++j) {
    out += StrCat(j ? ", " : "", names[j], " = ", values[j]);
  }
  return out;
}

template <class Form>
struct Residual {
  double x, y, inv_sigma;
  std::array<double, Form::kParams> scale;
  template <class T>
  bool operator()(const T* scaled, T* r) const {
    T p[Form::kParams];
    for (int j = 0; j < Form::kParams; ++j) p[j] = scaled[j] * scale[j];
    const T f = Form::Eval(p, x);
    using std::isfinite;
    if (!isfinite(f)) return false;  // outside the model's domain: Ceres rejects the step
    r[0] = (T(y) - f) * inv_sigma;
    return true;
  }
};

// Sign constraints: +1 parameter > 0, -1 parameter < 0, 0 free.
template <class Form>
CurveFit Solve(CurveModel model, const CurveData& d, const std::array<double, Form::kParams>& start,
               const std::array<int, Form::kParams>& sign,
               const std::array<double, Form::kParams>& fallback_scale, std::string_view label,
               Weighting weighting, const FitOptions& options) {
  constexpr int P = Form::kParams;
  const auto names = ParamNames(model);
  const bool weighted = weighting != Weighting::kConstant;
  SEEDBED_ASSERT(weighted == !d.sigma.empty());
  // Parameters are solved for in units of their starting values, residuals in units of sigma
  // (or of the data's RMS when unweighted), so that Ceres sees a problem of order one.
  std::array<double, P> scale;
  std::array<double, P> scaled;
  for (int j = 0; j < P; ++j) {
    scale[j] = start[j] != 0 ? std::abs(start[j]) : fallback_scale[j];
    scaled[j] = start[j] / scale[j];
  }
  const double y_unit = weighted ? 1.0 : RootMeanSquare(d.y);
  ceres::Problem problem;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const double inv_sigma = 1.0 / (weighted ? d.sigma[i] : y_unit);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Residual<Form>, 1, P>(
                                 new Residual<Form>{d.x[i], d.y[i], inv_sigma, scale}),
                             nullptr, scaled.data());
  }
  for (int j = 0; j < P; ++j) {
    if (sign[j] > 0) problem.SetParameterLowerBound(scaled.data(), j, 0.0);
    if (sign[j] < 0) problem.SetParameterUpperBound(scaled.data(), j, 0.0);
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    Fail(label, ": the least-squares solve did not converge in ", options.max_iterations,
         " iterations (", summary.message, ")");
  }
  if (summary.termination_type != ceres::CONVERGENCE) {
    Fail(label, ": the least-squares solve failed: ", summary.message);
  }

  CurveFit fit;
  fit.model = model;
  fit.label = std::string(label);
  fit.params.resize(P);
  for (int j = 0; j < P; ++j) {
    fit.params[j] = scaled[j] * scale[j];
    if (!std::isfinite(fit.params[j]))
      Fail(label, ": the solve gave ", names[j], " = ", fit.params[j]);
    if (sign[j] != 0 && std::abs(scaled[j]) < 1e-9) {
      Fail(label, ": the best fit puts ", names[j], " on its bound 0 (", names[j],
           sign[j] > 0 ? " > 0" : " < 0", " is required); the data do not follow ",
           Formula(model, d.x_name, d.y_name));
    }
  }

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{scaled.data(), scaled.data()}};
  if (!covariance.Compute(blocks, &problem)) {
    Fail(label, ": the covariance is singular: the data do not determine all parameters of ",
         Formula(model, d.x_name, d.y_name), " (best fit ", ParamList(names, fit.params), ")");
  }
  Eigen::Matrix<double, P, P, Eigen::RowMajor> cov_scaled;
  covariance.GetCovarianceBlock(scaled.data(), scaled.data(), cov_scaled.data());

  const auto w = Weights(d);
  fit.n_points = static_cast<int>(d.x.size());
  fit.dof = fit.n_points - P;
  fit.data = d;
  fit.weighting = weighting;
  fit.iterations = static_cast<int>(summary.iterations.size());
  double y_mean = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const double f = EvaluateModel(model, fit.params, d.x[i]);
    fit.fitted.push_back(f);
    fit.residuals.push_back(d.y[i] - f);
    fit.ssr += std::pow(d.y[i] - f, 2);
    fit.chi2 += w[i] * std::pow(d.y[i] - f, 2);
    y_mean += d.y[i] / static_cast<double>(d.y.size());
  }
  double sst = 0;
  for (double y : d.y) sst += (y - y_mean) * (y - y_mean);
  fit.r_squared = 1.0 - fit.ssr / sst;
  fit.residual_std = std::sqrt(fit.chi2 / fit.dof);

  // The covariance Ceres returns is (J'J)^-1 of the scaled residuals; s^2 in the same units is
  // 2 cost / dof. Known sigmas (absolute mode) need no factor.
  const double factor =
      weighting == Weighting::kSigmaAbsolute ? 1.0 : 2.0 * summary.final_cost / fit.dof;
  fit.covariance.resize(P, P);
  fit.std_errors.resize(P);
  for (int i = 0; i < P; ++i) {
    for (int j = 0; j < P; ++j)
      fit.covariance(i, j) = factor * scale[i] * scale[j] * cov_scaled(i, j);
  }
  for (int j = 0; j < P; ++j) {
    const double var = fit.covariance(j, j);
    if (!(std::isfinite(var) && var > 0)) {
      Fail(label, ": the covariance is singular (variance of ", names[j], " = ", var, ")");
    }
    fit.std_errors[j] = std::sqrt(var);
  }
  return fit;
}

// Golden-section minimisation of a unimodal function on [lo, hi].
template <class F>
double GoldenSection(F f, double lo, double hi) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = hi - r * (hi - lo), e = lo + r * (hi - lo);
  double fc = f(c), fe = f(e);
  for (int it = 0; it < 100 && hi - lo > 1e-12 * (std::abs(lo) + std::abs(hi)); ++it) {
    if (fc < fe) {
      hi = e, e = c, fe = fc;
      c = hi - r * (hi - lo), fc = f(c);
    } else {
      lo = c, c = e, fc = fe;
      e = lo + r * (hi - lo), fe = f(e);
    }
  }
  return fc < fe ? c : e;
}

CurveFit FitExponentialOnce(const CurveData& data, ExponentialSign sign, std::string_view label,
                            Weighting weighting, const FitOptions& options) {
  const CurveModel model = CurveModel::kExponential;
  CheckData(model, data, label);
  const bool positive = sign == ExponentialSign::kPositive;
  const std::string form = Formula(CurveModel::kExponential, data.x_name, data.y_name) +
                           (positive ? " with a > 0, b > 0" : " with a < 0, b < 0");
  RequireIncreasing(data, label, form);

  // Profile the sum of squares over the rate b (a is linear given b), on a log grid of the
  // dimensionless rate u = |b| max|x| from 1e-3 (nearly linear) to 100 (a step at the first x).
  const auto w = Weights(data);
  const double x_scale = MaxAbs(data.x);
  const double sgn = positive ? 1.0 : -1.0;
  auto profile = [&](double log_u) {
    const double b = sgn * std::exp(log_u) / x_scale;
    std::vector<double> g(data.x.size());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = std::expm1(b * data.x[i]);
    LinearSolve s = SolveScale(data, w, g);
    if (!s.ok || s.k * sgn <= 0) s.ssr = std::numeric_limits<double>::infinity();
    return s;
  };
  constexpr int kGrid = 121;
  const double lo = std::log(1e-3), hi = std::log(1e2);
  auto grid_u = [&](int k) { return lo + (hi - lo) * k / (kGrid - 1); };
  int best = -1;
  double best_ssr = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kGrid; ++k) {
    const double ssr = profile(grid_u(k)).ssr;
    if (ssr < best_ssr) best_ssr = ssr, best = k;
  }
  if (best < 0) {
    Fail(label, ": no ", positive ? "a > 0" : "a < 0", " fits ", data.y_name, " for any ",
         positive ? "b > 0" : "b < 0", "; the form ", form, " does not describe these data");
  }
  if (best == 0) {
    Fail(label, ": ", data.y_name,
         positive ? " does not grow faster than linearly with " : " does not level off with ",
         data.x_name, " (the best rate b tends to 0); the ", positive ? "convex" : "saturating",
         " form ", form, " does not fit");
  }
  if (best == kGrid - 1) {
    Fail(label, ": the best rate |b| is beyond ", std::exp(hi) / x_scale, " per ", data.x_name,
         positive ? ": the rise is concentrated at the largest "
                  : ": the data saturate before the "
                    "smallest non-zero ",
         data.x_name, ", so b is not determined");
  }
  const double log_u =
      GoldenSection([&](double t) { return profile(t).ssr; }, grid_u(best - 1), grid_u(best + 1));
  const double b0 = sgn * std::exp(log_u) / x_scale;
  const double a0 = profile(log_u).k;
  const int s = positive ? 1 : -1;
  return Solve<ExponentialForm>(model, data, {a0, b0}, {s, s}, {1.0, 1.0}, label, weighting,
                                options);
}

CurveFit FitLinearOnce(const CurveData& data, std::string_view label, Weighting weighting,
                       const FitOptions& options) {
  const CurveModel model = CurveModel::kLinear;
  CheckData(model, data, label);
  // The weighted normal equations give the exact minimum; Ceres confirms it and supplies the
  // covariance on the same footing as the nonlinear fits.
  const auto w = Weights(data);
  double sw = 0, sx = 0, sy = 0;
  for (std::size_t i = 0; i < data.x.size(); ++i) {
    sw += w[i], sx += w[i] * data.x[i], sy += w[i] * data.y[i];
  }
  const double c1 = TrendSlope(data);
  const double c0 = (sy - c1 * sx) / sw;
  const double y_scale = std::max(RootMeanSquare(data.y), 1e-300);
  const double x_scale = std::max(MaxAbs(data.x), 1e-300);
  return Solve<LinearForm>(model, data, {c0, c1}, {0, 0}, {y_scale, y_scale / x_scale}, label,
                           weighting, options);
}

CurveFit FitPowerOnce(const CurveData& data, std::string_view label, Weighting weighting,
                      const FitOptions& options) {
  const CurveModel model = CurveModel::kPower;
  CheckData(model, data, label);
  const std::string form =
      Formula(CurveModel::kPower, data.x_name, data.y_name) + " with A < 0, B > 0, C < 0";
  RequireIncreasing(data, label, form);

  // Grid over B (relative to max|x|) and C, with A solved in closed form at each node.
  const auto w = Weights(data);
  const double x_scale = MaxAbs(data.x);
  const double x_min = *std::min_element(data.x.begin(), data.x.end());
  constexpr int kNB = 61, kNC = 41;  // log10(B / max|x|) in [-3, 3], log10(-C) in [-2, 2]
  auto grid_b = [&](int i) { return x_scale * std::pow(10.0, -3.0 + 6.0 * i / (kNB - 1)); };
  auto grid_c = [&](int j) { return -std::pow(10.0, -2.0 + 4.0 * j / (kNC - 1)); };
  int bi = -1, bj = -1;
  double best_ssr = std::numeric_limits<double>::infinity(), best_a = 0;
  std::vector<double> g(data.x.size());
  for (int i = 0; i < kNB; ++i) {
    const double b = grid_b(i);
    if (1.0 + x_min / b <= 0) continue;
    for (int j = 0; j < kNC; ++j) {
      const double c = grid_c(j);
      for (std::size_t k = 0; k < g.size(); ++k) g[k] = std::expm1(c * std::log1p(data.x[k] / b));
      const LinearSolve s = SolveScale(data, w, g);
      if (s.ok && s.k < 0 && s.ssr < best_ssr) best_ssr = s.ssr, best_a = s.k, bi = i, bj = j;
    }
  }
  if (bi < 0) {
    Fail(label, ": no A < 0 fits ", data.y_name, " for any B > 0, C < 0; the form ", form,
         " does not describe these data");
  }
  if (bi == 0 || bi == kNB - 1 || bj == 0 || bj == kNC - 1) {
    Fail(label, ": the best fit lies at the edge of the search range (B = ", grid_b(bi),
         ", C = ", grid_c(bj), "): the data do not determine the curvature of ", form,
         bi == kNB - 1 ? " (they are no more curved than an exponential in x)" : "");
  }
  return Solve<PowerForm>(model, data, {best_a, grid_b(bi), grid_c(bj)}, {-1, 1, -1},
                          {1.0, 1.0, 1.0}, label, weighting, options);
}

// Applies the weighting the options and data call for; `once` fits with given sigmas.
template <class Once>
CurveFit Weighted(CurveModel model, const CurveData& data, std::string_view label,
                  const FitOptions& options, Once once) {
  if (options.max_iterations < 1) {
    Fail(label, ": max_iterations = ", options.max_iterations, ": must be >= 1");
  }
  if (!data.sigma.empty()) {
    return once(data, options.sigma_mode == SigmaMode::kAbsolute ? Weighting::kSigmaAbsolute
                                                                 : Weighting::kSigmaRelative);
  }
  if (options.error_model == ErrorModel::kConstant) return once(data, Weighting::kConstant);

  // Proportional scatter: iteratively reweighted least squares with sigma_i = |f(x_i)| from the
  // previous pass, starting from ordinary least squares.
  CheckData(model, data, label);
  CurveData used = data;
  if (model != CurveModel::kLinear) {
    used.x.clear();
    used.y.clear();
    for (std::size_t i = 0; i < data.x.size(); ++i) {
      if (data.x[i] != 0) used.x.push_back(data.x[i]), used.y.push_back(data.y[i]);
    }
    if (auto why = TooFewPoints(model, used)) {
      Fail(label, ": too few points for the proportional error model (which leaves out the ",
           data.x_name, " = 0 points): ", *why);
    }
  }
  CurveFit fit = once(used, Weighting::kConstant);
  constexpr int kPasses = 50;
  for (int pass = 0; pass < kPasses; ++pass) {
    CurveData reweighted = used;
    const double floor = 1e-9 * MaxAbs(fit.fitted);
    for (double f : fit.fitted) reweighted.sigma.push_back(std::max(std::abs(f), floor));
    CurveFit next;
    try {
      next = once(reweighted, Weighting::kProportional);
    } catch (const Error& e) {
      Fail(e.what(), " (proportional error model, reweighting pass ", pass + 1, ")");
    }
    bool settled = true;
    for (std::size_t j = 0; j < fit.params.size(); ++j) {
      const double change = std::abs(next.params[j] - fit.params[j]);
      if (change > 1e-10 * std::abs(next.params[j]) + 1e-6 * next.std_errors[j]) settled = false;
    }
    fit = std::move(next);
    if (settled) {
      fit.data.sigma.clear();
      return fit;
    }
  }
  Fail(label, ": the reweighting for the proportional error model did not settle in ", kPasses,
       " passes");
}

}  // namespace

CurveFit FitExponential(const CurveData& data, ExponentialSign sign, std::string_view label,
                        const FitOptions& options) {
  return Weighted(CurveModel::kExponential, data, label, options,
                  [&](const CurveData& d, Weighting w) {
                    return FitExponentialOnce(d, sign, label, w, options);
                  });
}

CurveFit FitLinear(const CurveData& data, std::string_view label, const FitOptions& options) {
  return Weighted(CurveModel::kLinear, data, label, options, [&](const CurveData& d, Weighting w) {
    return FitLinearOnce(d, label, w, options);
  });
}

CurveFit FitPower(const CurveData& data, std::string_view label, const FitOptions& options) {
  return Weighted(CurveModel::kPower, data, label, options, [&](const CurveData& d, Weighting w) {
    return FitPowerOnce(d, label, w, options);
  });
}

}  // namespace seedbed::calibration
