#include "calibration/calibrate/surrogate.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "seedbed/core/error.h"
#include "seedbed/core/rng.h"

namespace seedbed::calibration {

std::string_view SurrogateKindName(SurrogateKind kind) {
  switch (kind) {
    case SurrogateKind::kAuto:
      return "auto";
    case SurrogateKind::kQuadratic:
      return "quadratic";
    case SurrogateKind::kGaussianProcess:
      return "gp";
  }
  return "?";
}

SurrogateKind SurrogateKindFromName(std::string_view name) {
  if (name == "auto") return SurrogateKind::kAuto;
  if (name == "quadratic") return SurrogateKind::kQuadratic;
  if (name == "gp") return SurrogateKind::kGaussianProcess;
  Fail("surrogate kind '", name, "': must be one of auto, quadratic, gp");
}

int QuadraticTerms(int d) { return 1 + d + d * (d + 1) / 2; }

namespace {

void CheckData(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, std::string_view label) {
  if (x.rows() != y.size()) {
    Fail(label, ": ", x.rows(), " parameter points but ", y.size(), " values");
  }
  if (x.rows() < 3) Fail(label, ": ", x.rows(), " runs: a surrogate needs at least 3");
  if (!x.allFinite() || !y.allFinite()) Fail(label, ": non-finite parameter or value");
}

struct Standardised {
  double mean = 0;
  double scale = 1;
  Eigen::VectorXd z;
};

Standardised Standardise(const Eigen::VectorXd& y) {
  Standardised s;
  s.mean = y.mean();
  const double var = (y.array() - s.mean).square().sum() / y.size();
  s.scale = var > 0 ? std::sqrt(var) : 1.0;
  s.z = (y.array() - s.mean) / s.scale;
  return s;
}

CrossValidation MakeCrossValidation(const Eigen::VectorXd& residuals, const Eigen::VectorXd& y) {
  CrossValidation cv;
  cv.residuals = residuals;
  cv.rmse = std::sqrt(residuals.squaredNorm() / residuals.size());
  cv.max_abs = residuals.cwiseAbs().maxCoeff();
  const double sst = (y.array() - y.mean()).square().sum();
  cv.q2 = sst > 0 ? 1 - residuals.squaredNorm() / sst : (residuals.squaredNorm() == 0 ? 1 : 0);
  return cv;
}

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// ---- quadratic response surface with ridge -----------------------------------------------

class QuadraticSurface final : public Surrogate {
 public:
  QuadraticSurface(int d, double mean, double scale, Eigen::VectorXd beta, double ridge,
                   double relative_ridge, double rms)
      : d_(d),
        mean_(mean),
        scale_(scale),
        beta_(std::move(beta)),
        ridge_(ridge),
        relative_ridge_(relative_ridge),
        rms_(rms) {}

  static Eigen::VectorXd Features(const Eigen::VectorXd& u) {
    const int d = static_cast<int>(u.size());
    Eigen::VectorXd f(QuadraticTerms(d));
    const Eigen::VectorXd c = u.array() - 0.5;
    int k = 0;
    f(k++) = 1;
    for (int i = 0; i < d; ++i) f(k++) = c(i);
    for (int i = 0; i < d; ++i) {
      for (int j = i; j < d; ++j) f(k++) = c(i) * c(j);
    }
    return f;
  }

  int Dims() const override { return d_; }
  SurrogateKind Kind() const override { return SurrogateKind::kQuadratic; }

  double Value(const Eigen::VectorXd& u, Eigen::VectorXd* gradient) const override {
    const double z = Features(u).dot(beta_);
    if (gradient) {
      const Eigen::VectorXd c = u.array() - 0.5;
      gradient->setZero(d_);
      int k = 1;
      for (int i = 0; i < d_; ++i) (*gradient)(i) += beta_(k++);
      for (int i = 0; i < d_; ++i) {
        for (int j = i; j < d_; ++j) {
          (*gradient)(i) += beta_(k) * c(j);
          (*gradient)(j) += beta_(k) * c(i);
          ++k;
        }
      }
      *gradient *= scale_;
    }
    return mean_ + scale_ * z;
  }

  double PredictiveStd(const Eigen::VectorXd&) const override { return loo_.rmse; }

  std::string Describe() const override {
    return StrCat("quadratic, ", beta_.size(), " coefficients, ridge ", Fmt(relative_ridge_),
                  ", residual rms ", Fmt(rms_));
  }

  std::vector<std::pair<std::string, Eigen::VectorXd>> Settings() const override {
    Eigen::VectorXd ridge(2);
    ridge << ridge_, relative_ridge_;
    return {{"coefficients", beta_ * scale_}, {"ridge", ridge}};
  }

  void SetQuality(CrossValidation cv, double noise) {
    loo_ = std::move(cv);
    noise_std_ = noise;
  }

 private:
  int d_;
  double mean_, scale_;
  Eigen::VectorXd beta_;  // in standardised units
  double ridge_, relative_ridge_, rms_;
};

// ---- Gaussian process ---------------------------------------------------------------------

// Bounds of the hyperparameters (unit-cube inputs, standardised outputs), reached through
// x = lo + (hi - lo) * sigmoid(q) on log x, so that the search is unconstrained and smooth.
constexpr double kLogLengthLo = -3.9120230054281461;  // log 0.02
constexpr double kLogLengthHi = 2.9957322735539909;   // log 20
constexpr double kLogSignalLo = -2.3025850929940455;  // log 0.1
constexpr double kLogSignalHi = 2.3025850929940455;   // log 10
constexpr double kLogNoiseLo = -9.2103403719761836;   // log 1e-4
constexpr double kLogNoiseHi = 0.0;                   // log 1
constexpr double kJitter = 1e-10;

double Sigmoid(double q) { return 1 / (1 + std::exp(-q)); }

struct GpHyper {
  Eigen::VectorXd length;  // d
  double signal = 1;       // sigma_f
  double noise = 1e-2;     // sigma_n
  // d log(length_k) / d q_k, d log(signal) / d q, d log(noise) / d q
  Eigen::VectorXd dlog;
  static GpHyper FromParams(const double* q, int d) {
    GpHyper h;
    h.length.resize(d);
    h.dlog.resize(d + 2);
    for (int k = 0; k < d; ++k) {
      const double s = Sigmoid(q[k]);
      h.length(k) = std::exp(kLogLengthLo + (kLogLengthHi - kLogLengthLo) * s);
      h.dlog(k) = (kLogLengthHi - kLogLengthLo) * s * (1 - s);
    }
    const double sf = Sigmoid(q[d]);
    h.signal = std::exp(kLogSignalLo + (kLogSignalHi - kLogSignalLo) * sf);
    h.dlog(d) = (kLogSignalHi - kLogSignalLo) * sf * (1 - sf);
    const double sn = Sigmoid(q[d + 1]);
    h.noise = std::exp(kLogNoiseLo + (kLogNoiseHi - kLogNoiseLo) * sn);
    h.dlog(d + 1) = (kLogNoiseHi - kLogNoiseLo) * sn * (1 - sn);
    return h;
  }
};

// Kernel matrix without the noise: sf^2 exp(-1/2 sum_k (xi_k - xj_k)^2 / l_k^2).
Eigen::MatrixXd SignalKernel(const Eigen::MatrixXd& x, const GpHyper& h) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd k(n, n);
  const Eigen::ArrayXd inv_l2 = h.length.array().square().inverse();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i; j < n; ++j) {
      const double r2 = ((x.row(i) - x.row(j)).array().square().transpose() * inv_l2).sum();
      k(i, j) = k(j, i) = h.signal * h.signal * std::exp(-0.5 * r2);
    }
  }
  return k;
}

class NegLogLikelihood final : public ceres::FirstOrderFunction {
 public:
  NegLogLikelihood(const Eigen::MatrixXd& x, const Eigen::VectorXd& z) : x_(x), z_(z) {}
  int NumParameters() const override { return static_cast<int>(x_.cols()) + 2; }

  bool Evaluate(const double* q, double* cost, double* gradient) const override {
    const int d = static_cast<int>(x_.cols());
    const Eigen::Index n = x_.rows();
    const GpHyper h = GpHyper::FromParams(q, d);
    const Eigen::MatrixXd kf = SignalKernel(x_, h);
    Eigen::MatrixXd k = kf;
    k.diagonal().array() += h.noise * h.noise + kJitter * h.signal * h.signal;
    Eigen::LLT<Eigen::MatrixXd> llt(k);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::VectorXd alpha = llt.solve(z_);
    const Eigen::MatrixXd l = llt.matrixL();
    *cost = 0.5 * z_.dot(alpha) + l.diagonal().array().log().sum() +
            0.5 * static_cast<double>(n) * std::log(2 * 3.141592653589793);
    if (!std::isfinite(*cost)) return false;
    if (gradient) {
      // d NLL / d p = 1/2 tr((K^-1 - alpha alpha') dK/dp)
      const Eigen::MatrixXd w =
          llt.solve(Eigen::MatrixXd::Identity(n, n)) - alpha * alpha.transpose();
      for (int m = 0; m < d; ++m) {
        const double inv_l2 = 1 / (h.length(m) * h.length(m));
        double g = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
          for (Eigen::Index j = 0; j < n; ++j) {
            const double dx = x_(i, m) - x_(j, m);
            g += w(i, j) * kf(i, j) * dx * dx * inv_l2;  // dK/dlog l_m
          }
        }
        gradient[m] = 0.5 * g * h.dlog(m);
      }
      gradient[d] = 0.5 * (w.cwiseProduct(2 * kf)).sum() * h.dlog(d);
      gradient[d + 1] = 0.5 * w.trace() * 2 * h.noise * h.noise * h.dlog(d + 1);
    }
    return true;
  }

 private:
  const Eigen::MatrixXd& x_;
  const Eigen::VectorXd& z_;
};

class GaussianProcess final : public Surrogate {
 public:
  GaussianProcess(Eigen::MatrixXd x, const Standardised& s, GpHyper h)
      : x_(std::move(x)), mean_(s.mean), scale_(s.scale), h_(std::move(h)) {
    const Eigen::Index n = x_.rows();
    Eigen::MatrixXd k = SignalKernel(x_, h_);
    k.diagonal().array() += h_.noise * h_.noise + kJitter * h_.signal * h_.signal;
    llt_.compute(k);
    if (llt_.info() != Eigen::Success) {
      throw InternalError("Gaussian process: kernel matrix not positive definite");
    }
    alpha_ = llt_.solve(s.z);
    const Eigen::MatrixXd kinv = llt_.solve(Eigen::MatrixXd::Identity(n, n));
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) r(i) = alpha_(i) / kinv(i, i) * scale_;
    Eigen::VectorXd y = (s.z.array() * scale_ + mean_).matrix();
    loo_ = MakeCrossValidation(r, y);
    noise_std_ = h_.noise * scale_;
  }

  int Dims() const override { return static_cast<int>(x_.cols()); }
  SurrogateKind Kind() const override { return SurrogateKind::kGaussianProcess; }

  Eigen::VectorXd KernelVector(const Eigen::VectorXd& u) const {
    Eigen::VectorXd k(x_.rows());
    const Eigen::ArrayXd inv_l2 = h_.length.array().square().inverse();
    for (Eigen::Index i = 0; i < x_.rows(); ++i) {
      const double r2 = ((x_.row(i).transpose() - u).array().square() * inv_l2).sum();
      k(i) = h_.signal * h_.signal * std::exp(-0.5 * r2);
    }
    return k;
  }

  double Value(const Eigen::VectorXd& u, Eigen::VectorXd* gradient) const override {
    const Eigen::VectorXd k = KernelVector(u);
    if (gradient) {
      gradient->setZero(u.size());
      for (Eigen::Index i = 0; i < x_.rows(); ++i) {
        const double w = alpha_(i) * k(i);
        for (Eigen::Index m = 0; m < u.size(); ++m) {
          (*gradient)(m) -= w * (u(m) - x_(i, m)) / (h_.length(m) * h_.length(m));
        }
      }
      *gradient *= scale_;
    }
    return mean_ + scale_ * k.dot(alpha_);
  }

  double PredictiveStd(const Eigen::VectorXd& u) const override {
    const Eigen::VectorXd k = KernelVector(u);
    const double var = h_.signal * h_.signal - k.dot(llt_.solve(k));
    return scale_ * std::sqrt(std::max(var, 0.0));
  }

  std::string Describe() const override {
    std::string ls;
    for (Eigen::Index m = 0; m < h_.length.size(); ++m) {
      if (m > 0) ls += ' ';
      ls += Fmt(h_.length(m));
    }
    return StrCat("Gaussian process, length scales [", ls, "], signal ", Fmt(h_.signal * scale_),
                  ", nugget ", Fmt(h_.noise * scale_));
  }

  std::vector<std::pair<std::string, Eigen::VectorXd>> Settings() const override {
    Eigen::VectorXd sf(1), sn(1);
    sf << h_.signal * scale_;
    sn << h_.noise * scale_;
    return {{"length_scales", h_.length}, {"signal_std", sf}, {"noise_std", sn}};
  }

 private:
  Eigen::MatrixXd x_;
  double mean_, scale_;
  GpHyper h_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd alpha_;
};

}  // namespace

std::unique_ptr<Surrogate> FitQuadratic(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        std::string_view label, double ridge) {
  CheckData(x, y, label);
  const int d = static_cast<int>(x.cols());
  const Eigen::Index n = x.rows();
  const int m = QuadraticTerms(d);
  const Standardised s = Standardise(y);
  Eigen::MatrixXd phi(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    phi.row(i) = QuadraticSurface::Features(x.row(i).transpose()).transpose();
  }
  const Eigen::MatrixXd gram = phi.transpose() * phi;
  const double base = std::max(gram.trace() / m, 1e-300);
  Eigen::VectorXd best_beta;
  double best_press = std::numeric_limits<double>::infinity(), best_ridge = 0, best_trace = 0;
  Eigen::VectorXd best_loo;
  // The ridge weights: a fixed one, or a grid relative to the mean diagonal of the Gram matrix.
  std::vector<double> ridges;
  if (ridge >= 0) {
    ridges.push_back(ridge);
  } else {
    for (int e = -12; e <= 3; ++e) ridges.push_back(base * std::pow(10.0, e));
  }
  for (const double lambda : ridges) {
    Eigen::MatrixXd a = gram;
    a.diagonal().tail(m - 1).array() += lambda;
    a(0, 0) += 1e-14 * base;  // keeps a constant-free design solvable
    Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::VectorXd beta = ldlt.solve(phi.transpose() * s.z);
    const Eigen::MatrixXd ainv_phit = ldlt.solve(phi.transpose());  // m x n
    Eigen::VectorXd loo(n);
    double press = 0, trace = 0;
    bool ok = beta.allFinite();
    for (Eigen::Index i = 0; i < n && ok; ++i) {
      const double hii = phi.row(i).dot(ainv_phit.col(i));
      trace += hii;
      const double e_i = s.z(i) - phi.row(i).dot(beta);
      if (!(1 - hii > 1e-10)) {
        ok = false;
        break;
      }
      loo(i) = e_i / (1 - hii);
      press += loo(i) * loo(i);
    }
    if (ok && press < best_press) {
      best_press = press, best_ridge = lambda, best_beta = beta, best_loo = loo, best_trace = trace;
    }
  }
  if (!std::isfinite(best_press)) {
    Fail(label, ": the quadratic surface cannot be fitted to ", n, " runs");
  }
  const double ssr = (s.z - phi * best_beta).squaredNorm();
  const double dof = static_cast<double>(n) - best_trace;
  auto q = std::make_unique<QuadraticSurface>(d, s.mean, s.scale, best_beta, best_ridge,
                                              best_ridge / base, std::sqrt(ssr / n) * s.scale);
  CrossValidation cv = MakeCrossValidation(best_loo * s.scale, y);
  const double noise = dof > 0.5 ? std::sqrt(ssr / dof) * s.scale : cv.rmse;
  q->SetQuality(std::move(cv), noise);
  return q;
}

std::unique_ptr<Surrogate> FitGaussianProcess(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                              std::string_view label,
                                              const SurrogateOptions& options) {
  CheckData(x, y, label);
  const int d = static_cast<int>(x.cols());
  const Standardised s = Standardise(y);
  Rng rng(options.seed);
  std::vector<double> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int start = 0; start < std::max(1, options.gp_starts); ++start) {
    std::vector<double> q(d + 2, 0.0);
    if (start > 0) {
      for (auto& v : q) v = rng.Uniform(-3, 3);
    }
    ceres::GradientProblem problem(new NegLogLikelihood(x, s.z));
    ceres::GradientProblemSolver::Options o;
    o.max_num_iterations = 200;
    o.logging_type = ceres::SILENT;
    ceres::GradientProblemSolver::Summary summary;
    double cost = 0;
    NegLogLikelihood check(x, s.z);
    if (!check.Evaluate(q.data(), &cost, nullptr)) continue;
    ceres::Solve(o, problem, q.data(), &summary);
    if (!check.Evaluate(q.data(), &cost, nullptr)) continue;
    if (cost < best_cost) best_cost = cost, best = q;
  }
  if (best.empty()) Fail(label, ": the Gaussian process cannot be fitted to ", x.rows(), " runs");
  return std::make_unique<GaussianProcess>(x, s, GpHyper::FromParams(best.data(), d));
}

std::unique_ptr<Surrogate> FitSurrogate(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        std::string_view label, const SurrogateOptions& options) {
  switch (options.kind) {
    case SurrogateKind::kQuadratic:
      return FitQuadratic(x, y, label);
    case SurrogateKind::kGaussianProcess:
      return FitGaussianProcess(x, y, label, options);
    case SurrogateKind::kAuto:
      break;
  }
  auto quadratic = FitQuadratic(x, y, label);
  auto gp = FitGaussianProcess(x, y, label, options);
  return gp->Loo().rmse < quadratic->Loo().rmse ? std::move(gp) : std::move(quadratic);
}

}  // namespace seedbed::calibration
