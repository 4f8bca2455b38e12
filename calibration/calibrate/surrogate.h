// Surrogates of one DEM observation (an SC or an Fn0 value at one measurement condition) as a
// smooth function of the free parameters, fitted to the DEM runs made so far, for the least
// squares of `seedbed calibrate` (docs/calibration.md, "Surrogates").
//
// Inputs are the parameters in unit coordinates u in [0, 1]^d (calibrate/parameters.h maps them
// to and from physical values, linearly or logarithmically); outputs are in the observation's
// unit. Two kinds:
//
// - kQuadratic: a full quadratic polynomial in (u - 1/2) with a ridge penalty on every
//   coefficient but the constant, the ridge weight chosen to minimise the leave-one-out error
//   (closed form for a linear smoother: e_i / (1 - H_ii), H the hat matrix). Exact on quadratic
//   functions (the smallest ridge wins there); with fewer runs than coefficients the ridge keeps
//   it determined.
// - kGaussianProcess: a Gaussian process with a constant mean (the data's mean), a squared
//   exponential kernel with one length scale per parameter (ARD), a signal variance and a noise
//   variance (the "nugget": the DEM's own run-to-run scatter), all fitted by maximising the log
//   marginal likelihood (Ceres' L-BFGS, several starts, bounded by smooth transforms). Its
//   leave-one-out residuals are closed form too: (K^-1 y)_i / (K^-1)_ii.
//
// Both report the leave-one-out (LOO) cross-validation of the fit: the RMSE, the predictive
// Q^2 = 1 - PRESS / SST and the largest error, and an estimate of the noise of the data (GP: the
// fitted nugget; quadratic: sqrt(SSR / (n - trace H))). kAuto fits both and keeps the one with
// the smaller LOO RMSE. Fitting throws seedbed::Error for fewer than 3 runs, mismatched sizes or
// non-finite data.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace seedbed::calibration {

enum class SurrogateKind { kAuto, kQuadratic, kGaussianProcess };
std::string_view SurrogateKindName(SurrogateKind kind);  // "auto", "quadratic", "gp"
SurrogateKind SurrogateKindFromName(std::string_view name);

// A smooth model of one value over u in [0, 1]^d: what the least squares needs.
class ObservationModel {
 public:
  virtual ~ObservationModel() = default;
  virtual int Dims() const = 0;
  // Value at u; with `gradient` non-null also d value / d u (size Dims()).
  virtual double Value(const Eigen::VectorXd& u, Eigen::VectorXd* gradient = nullptr) const = 0;
};

struct CrossValidation {
  double rmse = 0;     // sqrt(mean LOO residual^2), in the observation's unit
  double q2 = 0;       // 1 - PRESS / sum (y - mean)^2; 1 is perfect, <= 0 no better than mean
  double max_abs = 0;  // largest |LOO residual|
  Eigen::VectorXd residuals;  // y_i - prediction without run i
};

class Surrogate : public ObservationModel {
 public:
  virtual SurrogateKind Kind() const = 0;
  // Predictive standard deviation of the smooth function at u (GP: from its posterior;
  // quadratic: the LOO RMSE, the same everywhere).
  virtual double PredictiveStd(const Eigen::VectorXd& u) const = 0;
  // Fitted settings in words ("ridge 1.2e-06", "length scales 0.31 0.92, nugget 2.1 kPa").
  virtual std::string Describe() const = 0;
  // Named fitted settings for the output file (length scales, ridge ...).
  virtual std::vector<std::pair<std::string, Eigen::VectorXd>> Settings() const = 0;

  const CrossValidation& Loo() const { return loo_; }
  double NoiseStd() const { return noise_std_; }

 protected:
  CrossValidation loo_;
  double noise_std_ = 0;
};

struct SurrogateOptions {
  SurrogateKind kind = SurrogateKind::kAuto;
  int gp_starts = 6;  // starts of the marginal-likelihood search
  std::uint64_t seed = 1;
};

// x: n x d in [0, 1]^d, y: n values. `label` starts error messages. `ridge` >= 0 fixes the
// ridge weight lambda (absolute: the penalty lambda |beta|^2 on the coefficients of the
// standardised values, which is the same as on the values themselves since the constant is not
// penalised); the default (< 0) chooses it by leave-one-out error. Settings() reports "ridge" as
// [lambda, lambda relative to the mean diagonal of the Gram matrix].
std::unique_ptr<Surrogate> FitQuadratic(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        std::string_view label, double ridge = -1);
std::unique_ptr<Surrogate> FitGaussianProcess(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                              std::string_view label,
                                              const SurrogateOptions& options = {});
// The kind asked for, or under kAuto the better of both by LOO RMSE.
std::unique_ptr<Surrogate> FitSurrogate(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        std::string_view label,
                                        const SurrogateOptions& options = {});

// Number of coefficients of the full quadratic in d variables: 1 + d + d (d + 1) / 2.
int QuadraticTerms(int d);

}  // namespace seedbed::calibration
