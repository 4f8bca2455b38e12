#include "seedbed/particles/size_distribution.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/error.h"

namespace seedbed::particles {

namespace {

constexpr double kSqrt2 = 1.4142135623730951;

// Standard normal CDF; accurate in the lower tail (z < 0), where it is used.
double Phi(double z) { return 0.5 * std::erfc(-z / kSqrt2); }
double Pdf(double z) { return std::exp(-0.5 * z * z) * 0.3989422804014327; }

// The z in [lo, hi] with Phi(z) = p, by Newton's method safeguarded with bisection.
double InversePhi(double p, double lo, double hi) {
  double z = 0.5 * (lo + hi);
  for (int iter = 0; iter < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(z)); ++iter) {
    const double f = Phi(z) - p;
    if (f == 0) return z;
    if (f > 0) {
      hi = z;
    } else {
      lo = z;
    }
    const double d = Pdf(z);
    double next = d > 0 ? z - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - z) < 1e-16 * std::max(1.0, std::abs(z))) return next;
    z = next;
  }
  return z;
}

void CheckPositiveFinite(double v, const char* what) {
  if (!std::isfinite(v) || !(v > 0)) Fail("size distribution: ", what, " = ", v, ": must be > 0");
}

}  // namespace

SizeDistribution::SizeDistribution(Kind kind, double min, double max, double mean, double sd)
    : kind_(kind), min_(min), max_(max), mean_(mean), sd_(sd) {}

SizeDistribution SizeDistribution::Uniform(double min, double max) {
  CheckPositiveFinite(min, "min");
  CheckPositiveFinite(max, "max");
  if (min > max) Fail("size distribution: min = ", min, " > max = ", max);
  return SizeDistribution(Kind::kUniform, min, max, 0.5 * (min + max), 0);
}

SizeDistribution SizeDistribution::Fixed(double value) {
  CheckPositiveFinite(value, "value");
  return SizeDistribution(Kind::kFixed, value, value, value, 0);
}

SizeDistribution SizeDistribution::Normal(double mean, double sd, double min, double max) {
  CheckPositiveFinite(min, "min");
  CheckPositiveFinite(max, "max");
  CheckPositiveFinite(sd, "sd");
  if (!std::isfinite(mean)) Fail("size distribution: mean = ", mean, ": must be finite");
  if (!(min < max)) Fail("size distribution: min = ", min, " must be < max = ", max);
  return SizeDistribution(Kind::kNormal, min, max, mean, sd);
}

SizeDistribution SizeDistribution::FromConfig(const Config& node) {
  const std::string kind = node.OneOf("distribution", "uniform", {"uniform", "fixed", "normal"});
  const auto origin = [&](const char* key) {
    return StrCat(node.Origin(), ": ", node.KeyPath(key));
  };
  if (kind == "fixed") return Fixed(node.Positive("value", 1.0));
  const double min = node.Positive("min", 0.6);
  const double max = node.Positive("max", 1.5);
  if (min > max) Fail(origin("min"), " = ", min, ": must be <= ", node.KeyPath("max"), " = ", max);
  if (kind == "uniform") return Uniform(min, max);
  if (!(min < max))
    Fail(origin("min"), " = ", min, ": must be < ", node.KeyPath("max"), " = ", max);
  const double mean = node.Get<double>("mean", 0.5 * (min + max));
  const double sd = node.Positive("sd", 0.25 * (max - min));
  return Normal(mean, sd, min, max);
}

double SizeDistribution::Sample(Rng& rng) const {
  switch (kind_) {
    case Kind::kFixed:
      return min_;
    case Kind::kUniform:
      return min_ + (max_ - min_) * rng.Uniform();
    case Kind::kNormal: {
      double a = (min_ - mean_) / sd_;
      double b = (max_ - mean_) / sd_;
      // Work in the lower tail, where Phi is accurate: mirror an interval above the mean.
      const bool mirrored = a > 0;
      if (mirrored) {
        const double t = a;
        a = -b;
        b = -t;
      }
      const double pa = Phi(a);
      const double pb = Phi(b);
      const double u = rng.Uniform();
      const double z = InversePhi(pa + u * (pb - pa), a, b);
      const double s = mean_ + sd_ * (mirrored ? -z : z);
      return std::clamp(s, min_, max_);
    }
  }
  throw InternalError("unknown size distribution");
}

double SizeDistribution::Moment(int power) const {
  switch (kind_) {
    case Kind::kFixed:
      return std::pow(min_, power);
    case Kind::kUniform:
      if (max_ == min_) return std::pow(min_, power);
      return (std::pow(max_, power + 1) - std::pow(min_, power + 1)) /
             ((power + 1) * (max_ - min_));
    case Kind::kNormal: {
      // Composite 8-point Gauss-Legendre over [min, max] of s^power times the density.
      static constexpr double kX[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                       0.9602898564975363};
      static constexpr double kW[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                       0.1012285362903763};
      constexpr int kPieces = 16;
      const double h = (max_ - min_) / kPieces;
      double num = 0, den = 0;
      for (int p = 0; p < kPieces; ++p) {
        const double mid = min_ + (p + 0.5) * h;
        for (int k = 0; k < 4; ++k) {
          for (int sign : {-1, 1}) {
            const double s = mid + sign * kX[k] * 0.5 * h;
            const double w = kW[k] * 0.5 * h * Pdf((s - mean_) / sd_);
            num += w * std::pow(s, power);
            den += w;
          }
        }
      }
      return num / den;
    }
  }
  throw InternalError("unknown size distribution");
}

double SizeDistribution::Mean() const { return Moment(1); }
double SizeDistribution::MeanCube() const { return Moment(3); }

std::string SizeDistribution::Describe() const {
  switch (kind_) {
    case Kind::kFixed:
      return StrCat("fixed ", min_);
    case Kind::kUniform:
      return StrCat("uniform [", min_, ", ", max_, "]");
    case Kind::kNormal:
      return StrCat("normal (mean ", mean_, ", sd ", sd_, ") truncated to [", min_, ", ", max_,
                    "]");
  }
  return "?";
}

}  // namespace seedbed::particles
