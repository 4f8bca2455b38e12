// Weighted nonlinear least-squares fits of one curve y(x) with Ceres: the paper's regressions
// (SPEC section 4) and the relations derived from them.
//
// Models (x and y in the units of the data; docs/fit.md derives and justifies each):
//   kExponential  y = a (exp(b x) - 1)          Fn0(h): a > 0, b > 0;  SC(h): a < 0, b < 0
//   kLinear       y = c0 + c1 x                 Fn0(v) at one depth; no sign constraints
//   kPower        y = A ((1 + x / B)^C - 1)     SC(Fn0): A < 0, B > 0, C < 0, which makes SC
//                                               increase with Fn0 with a decreasing slope
//
// Every fit finds its own starting values (a grid search on the nonlinear parameters with the
// linear one solved in closed form), then minimises sum_i ((y_i - f(x_i)) / sigma_i)^2 with
// Ceres' Levenberg-Marquardt under the sign bounds, and computes the parameter covariance with
// ceres::Covariance. The weighting (Weighting) decides sigma_i and the covariance:
//   kConstant       no sigma given, equal scatter:  cov = s^2 (J'J)^-1,  s^2 = SSR / (n - p)
//   kProportional   no sigma given, scatter proportional to the value (sigma_i = cv |f(x_i)|):
//                   iteratively reweighted least squares, cov = cv^2 (J'WJ)^-1 with
//                   cv^2 = chi2 / (n - p); points where the form is 0 whatever the parameters
//                   (x = 0 for the exponential and power forms) are left out
//   kSigmaAbsolute  sigma given, the 1-sigma uncertainty of each y:  cov = (J'WJ)^-1
//   kSigmaRelative  sigma given, only relative weights:  cov = chi2 / (n - p) (J'WJ)^-1
// with W = diag(1 / sigma_i^2). Standard errors are the square roots of the diagonal.
//
// Failure is never silent: each of these throws seedbed::Error, the message starting with the
// fit's label: fewer points than parameters + 1 (or too few distinct x), non-finite x, y or sigma,
// sigma <= 0, all y equal, data whose trend the form cannot follow (e.g. Fn0 decreasing with
// depth), a best fit on a sign bound or at the edge of the starting-value search, a failed or
// non-converged solve, and a singular covariance.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace seedbed::calibration {

enum class CurveModel { kExponential, kLinear, kPower };

// "exponential", "linear", "power" (the JSON names) and back; throws Error on an unknown name.
std::string_view ModelName(CurveModel model);
CurveModel ModelFromName(std::string_view name);
// Number of parameters and their names in order: {a, b}, {c0, c1}, {A, B, C}.
int NumParams(CurveModel model);
std::vector<std::string> ParamNames(CurveModel model);
// The formula in the data's variable names, e.g. "Fn0_N = a * (exp(b * depth_mm) - 1)".
std::string Formula(CurveModel model, std::string_view x_name, std::string_view y_name);
// y(x) for the given parameters (in ParamNames order).
double EvaluateModel(CurveModel model, const std::vector<double>& params, double x);

// Which of the paper's sign conventions an exponential fit keeps (as bounds).
enum class ExponentialSign {
  kPositive,  // a > 0, b > 0: increasing, convex (Fn0 against depth)
  kNegative,  // a < 0, b < 0: increasing, concave, saturating at -a (SC against depth)
};

// How the points are weighted and the covariance scaled (see the header comment).
enum class Weighting { kConstant, kProportional, kSigmaAbsolute, kSigmaRelative };
// "constant", "proportional", "sigma_absolute", "sigma_relative" and back (throws on others).
std::string_view WeightingName(Weighting weighting);
Weighting WeightingFromName(std::string_view name);

// For points without sigma: equal scatter (ordinary least squares, as the paper's regressions)
// or scatter proportional to the value.
enum class ErrorModel { kConstant, kProportional };
// For points with sigma: sigma is the 1-sigma uncertainty, or only a relative weight.
enum class SigmaMode { kAbsolute, kRelative };
ErrorModel ErrorModelFromName(std::string_view name);  // "constant", "proportional"
SigmaMode SigmaModeFromName(std::string_view name);    // "absolute", "relative"

struct CurveData {
  std::string x_name = "x";  // column names, used in messages, formulas and output
  std::string y_name = "y";
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> sigma;  // empty: unweighted; otherwise one 1-sigma value > 0 per point
};

struct FitOptions {
  ErrorModel error_model = ErrorModel::kConstant;  // used when the data have no sigma
  SigmaMode sigma_mode = SigmaMode::kAbsolute;     // used when they do
  int max_iterations = 200;  // Levenberg-Marquardt iterations before "did not converge"
};

struct CurveFit {
  CurveModel model = CurveModel::kLinear;
  std::string label;           // e.g. "Fn0(h) at v = 0.6 m/s"
  std::vector<double> params;  // in ParamNames(model) order
  std::vector<double> std_errors;
  Eigen::MatrixXd covariance;  // p x p, same order
  Weighting weighting = Weighting::kConstant;
  double r_squared = 0;           // 1 - SSR / SST in data units, whatever the weighting
  double ssr = 0;                 // sum of squared residuals y - f, in y units squared
  double chi2 = 0;                // sum of ((y - f) / sigma)^2; = ssr for kConstant; for
                                  // kProportional sigma_i = |f(x_i)|
  double residual_std = 0;        // sqrt(chi2 / dof): s in y units (kConstant), the relative
                                  // scatter cv (kProportional), sqrt of reduced chi2 (sigma)
  int n_points = 0;               // points used
  int dof = 0;                    // n_points - number of parameters
  int iterations = 0;             // Ceres iterations (of the last reweighting pass)
  CurveData data;                 // the points used; sigma as given (empty unless kSigma*)
  std::vector<double> fitted;     // f(x_i)
  std::vector<double> residuals;  // y_i - f(x_i)

  double operator()(double x) const { return EvaluateModel(model, params, x); }
  // Standard error of the fitted value at x (delta method: sqrt(g' cov g), g = df/dparams).
  double StdErrorAt(double x) const;
  // A parameter or its standard error by name ("a", "c1", "B"); throws Error on an unknown name.
  double Param(std::string_view name) const;
  double StdError(std::string_view name) const;
};

// Why `data` cannot be fitted with `model` for lack of points (fewer than parameters + 1, or
// fewer distinct x than the model needs to be determined), or nullopt when it has enough.
std::optional<std::string> TooFewPoints(CurveModel model, const CurveData& data);

// The fits. `label` starts every error message and is stored in the result.
CurveFit FitExponential(const CurveData& data, ExponentialSign sign, std::string_view label,
                        const FitOptions& options = {});
CurveFit FitLinear(const CurveData& data, std::string_view label, const FitOptions& options = {});
CurveFit FitPower(const CurveData& data, std::string_view label, const FitOptions& options = {});

}  // namespace seedbed::calibration
