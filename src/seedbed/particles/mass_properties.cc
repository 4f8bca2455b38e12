#include "seedbed/particles/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "seedbed/core/error.h"

namespace seedbed::particles {

namespace {

// ---------------------------------------------------------------------------------------------
// Area moments of disks and of unions of disks in the (y, z) plane.

// Weights, in this order: 1, y, z, y^2, z^2, y z.
constexpr int kAreaMoments = 6;
using AreaMoments = std::array<double, kAreaMoments>;

struct Disk {
  double y;
  double z;
  double r;
};

AreaMoments DiskMoments(const Disk& d) {
  const double a = kPi * d.r * d.r;
  const double q = d.r * d.r / 4;
  return {a, a * d.y, a * d.z, a * (d.y * d.y + q), a * (d.z * d.z + q), a * d.y * d.z};
}

// Antiderivatives of cos^m t sin^n t for the (m, n) that Green's theorem needs below.
struct TrigIntegrals {
  double k10, k20, k30, k40, k11, k21, k31, k12, k22;
};

TrigIntegrals Antiderivatives(double t) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  const double c2 = c * c;
  const double s2 = s * s;
  return {
      s,                                        // cos
      0.5 * (t + s * c),                        // cos^2
      s - s * s2 / 3,                           // cos^3
      0.375 * t + s * c * (0.375 + 0.25 * c2),  // cos^4
      0.5 * s2,                                 // cos sin
      -c * c2 / 3,                              // cos^2 sin
      -0.25 * c2 * c2,                          // cos^3 sin
      s * s2 / 3,                               // cos sin^2
      0.125 * (t - s * c * (c2 - s2)),          // cos^2 sin^2
  };
}

// Green's theorem: int_A y^p z^q dA = oint y^(p+1) z^q / (p+1) dz, counter-clockwise. On the arc
// (y, z) = (a + r cos t, b + r sin t), t0 <= t <= t1, dz = r cos t dt; expanding the powers
// leaves the integrals of cos^m sin^n above.
AreaMoments ArcMoments(const Disk& d, double t0, double t1) {
  const TrigIntegrals f1 = Antiderivatives(t1);
  const TrigIntegrals f0 = Antiderivatives(t0);
  const double k10 = f1.k10 - f0.k10, k20 = f1.k20 - f0.k20, k30 = f1.k30 - f0.k30,
               k40 = f1.k40 - f0.k40, k11 = f1.k11 - f0.k11, k21 = f1.k21 - f0.k21,
               k31 = f1.k31 - f0.k31, k12 = f1.k12 - f0.k12, k22 = f1.k22 - f0.k22;
  const double a = d.y, b = d.z, r = d.r;
  const double r2 = r * r, r3 = r2 * r, r4 = r2 * r2;
  return {
      a * r * k10 + r2 * k20,
      0.5 * (a * a * r * k10 + 2 * a * r2 * k20 + r3 * k30),
      a * b * r * k10 + a * r2 * k11 + b * r2 * k20 + r3 * k21,
      (a * a * a * r * k10 + 3 * a * a * r2 * k20 + 3 * a * r3 * k30 + r4 * k40) / 3,
      a * b * b * r * k10 + 2 * a * b * r2 * k11 + a * r3 * k12 + b * b * r2 * k20 +
          2 * b * r3 * k21 + r4 * k22,
      0.5 * (a * a * b * r * k10 + a * a * r2 * k11 + 2 * a * b * r2 * k20 + 2 * a * r3 * k21 +
             b * r3 * k30 + r4 * k31),
  };
}

constexpr double kTwoPi = 2 * kPi;

struct Arc {
  double t0;
  double t1;
};

// Area moments of the union of `disks` (radius <= 0 means absent).
AreaMoments UnionMoments(std::span<const Disk> disks, std::vector<Arc>& covered) {
  AreaMoments total{};
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const Disk& di = disks[i];
    if (!(di.r > 0)) continue;
    covered.clear();
    bool hidden = false;
    for (std::size_t j = 0; j < disks.size() && !hidden; ++j) {
      const Disk& dj = disks[j];
      if (j == i || !(dj.r > 0)) continue;
      const double dy = dj.y - di.y;
      const double dz = dj.z - di.z;
      const double d = std::hypot(dy, dz);
      if (d + di.r <= dj.r) {
        // Disk i lies inside disk j; of two identical disks the first one is kept.
        if (di.r < dj.r || j < i) hidden = true;
        continue;
      }
      if (d >= di.r + dj.r || d + dj.r <= di.r) continue;  // apart, or j inside i
      const double alpha = std::atan2(dz, dy);
      const double cos_beta =
          std::clamp((di.r * di.r + d * d - dj.r * dj.r) / (2 * di.r * d), -1.0, 1.0);
      const double beta = std::acos(cos_beta);
      double start = std::fmod(alpha - beta, kTwoPi);
      if (start < 0) start += kTwoPi;
      const double end = start + 2 * beta;
      if (end <= kTwoPi) {
        covered.push_back({start, end});
      } else {
        covered.push_back({start, kTwoPi});
        covered.push_back({0, end - kTwoPi});
      }
    }
    if (hidden) continue;
    std::sort(covered.begin(), covered.end(),
              [](const Arc& x, const Arc& y) { return x.t0 < y.t0; });
    const auto add_arc = [&](double t0, double t1) {
      if (t1 <= t0) return;
      const AreaMoments m = ArcMoments(di, t0, t1);
      for (std::size_t k = 0; k < kAreaMoments; ++k) total[k] += m[k];
    };
    double t = 0;
    for (const Arc& a : covered) {
      add_arc(t, a.t0);
      t = std::max(t, a.t1);
    }
    add_arc(t, kTwoPi);
  }
  return total;
}

// O_w = sum of disk moments - union moments, for the six area weights; and A, the total disk
// area, which sizes the rounding allowance.
struct Overlap {
  AreaMoments value{};
  double disk_area = 0;
};

Overlap OverlapMoments(std::span<const Disk> disks, std::vector<Arc>& scratch) {
  Overlap o;
  AreaMoments sum{};
  for (const Disk& d : disks) {
    if (!(d.r > 0)) continue;
    const AreaMoments m = DiskMoments(d);
    for (std::size_t k = 0; k < kAreaMoments; ++k) sum[k] += m[k];
  }
  o.disk_area = sum[0];
  const AreaMoments u = UnionMoments(disks, scratch);
  for (std::size_t k = 0; k < kAreaMoments; ++k) o.value[k] = sum[k] - u[k];
  return o;
}

// ---------------------------------------------------------------------------------------------
// Volume moments about the reference point p0: 1, X, Y, Z, XX, YY, ZZ, XY, XZ, YZ.

constexpr int kVolumeMoments = 10;
using VolumeMoments = std::array<double, kVolumeMoments>;
// For volume moment k: power of X, the area moment it multiplies, and its degree.
constexpr int kXPower[kVolumeMoments] = {0, 1, 0, 0, 2, 0, 0, 1, 1, 0};
constexpr std::size_t kAreaOf[kVolumeMoments] = {0, 0, 1, 2, 0, 3, 4, 1, 2, 5};
constexpr int kDegree[kVolumeMoments] = {0, 1, 1, 1, 2, 2, 2, 2, 2, 2};
// Area moment indices.
constexpr std::size_t k1 = 0, kY = 1, kZ = 2, kYY = 3, kZZ = 4, kYZ = 5;

struct Slab {
  double a = 0;
  double b = 0;
  VolumeMoments estimate{};
  VolumeMoments bound{};
  double score = 0;
};

// Integrates int x^p O_w(x) dx over slabs, with a guaranteed enclosure per slab. Coordinates
// are relative to the reference point (the disks' centres are (Y, Z), slab ends are X values).
class OverlapIntegrator {
 public:
  // `extent`: max |X|, |Y|, |Z| on the clump; `scale`: size of each moment, for scoring slabs.
  OverlapIntegrator(std::span<const Sphere> spheres, double extent, VolumeMoments scale)
      : spheres_(spheres.begin(), spheres.end()),
        extent_(extent),
        scale_(scale),
        disks_(spheres.size()) {}

  // Precondition: every sphere's x_i - r_i, x_i and x_i + r_i lie outside (a, b), so each disk
  // radius is monotone on the slab.
  Slab Evaluate(double a, double b) {
    Slab s;
    s.a = a;
    s.b = b;
    const double h = b - a;
    const double i1 = 0.5 * (b * b - a * a);        // int X dX
    const double i2 = (b * b * b - a * a * a) / 3;  // int X^2 dX
    const Overlap lo = At([&](std::size_t i) { return std::min(Rho(i, a), Rho(i, b)); });
    const Overlap hi = At([&](std::size_t i) { return std::max(Rho(i, a), Rho(i, b)); });

    // Enclosures [lower, upper] of each moment over the slab. For a weight w >= 0, O_w is
    // non-decreasing in every radius, so int O_w(rho(x)) dx lies between the values at rho_lo
    // and rho_hi. A product weight u v is written as ((c u + v / c)^2 - (c u - v / c)^2) / 4 for
    // any c > 0; with A, B, C the slab integrals of O for u^2, v^2 and u v, this gives centre
    // (C_lo + C_hi) / 2 and half-width (c^2 dA + dB / c^2) / 4, smallest, sqrt(dA dB) / 2, at
    // c^2 = sqrt(dB / dA).
    VolumeMoments lower, upper;
    const auto& L = lo.value;
    const auto& U = hi.value;
    const auto square = [&](int k, double l, double u) {
      lower[static_cast<std::size_t>(k)] = l;
      upper[static_cast<std::size_t>(k)] = u;
    };
    const auto product = [&](int k, double a_lo, double a_hi, double b_lo, double b_hi, double c_lo,
                             double c_hi) {
      const double half = 0.5 * std::sqrt(std::max(a_hi - a_lo, 0.0) * std::max(b_hi - b_lo, 0.0));
      const double centre = 0.5 * (c_lo + c_hi);
      square(k, centre - half, centre + half);
    };
    square(0, h * L[k1], h * U[k1]);
    product(1, h * L[k1], h * U[k1], i2 * L[k1], i2 * U[k1], i1 * L[k1], i1 * U[k1]);
    product(2, h * L[k1], h * U[k1], h * L[kYY], h * U[kYY], h * L[kY], h * U[kY]);
    product(3, h * L[k1], h * U[k1], h * L[kZZ], h * U[kZZ], h * L[kZ], h * U[kZ]);
    square(4, i2 * L[k1], i2 * U[k1]);
    square(5, h * L[kYY], h * U[kYY]);
    square(6, h * L[kZZ], h * U[kZZ]);
    product(7, i2 * L[k1], i2 * U[k1], h * L[kYY], h * U[kYY], i1 * L[kY], i1 * U[kY]);
    product(8, i2 * L[k1], i2 * U[k1], h * L[kZZ], h * U[kZZ], i1 * L[kZ], i1 * U[kZ]);
    product(9, h * L[kYY], h * U[kYY], h * L[kZZ], h * U[kZZ], h * L[kYZ], h * U[kYZ]);

    // Estimate: 2-point Gauss-Legendre on exact cross-sections.
    static const double kGauss = 0.5 / std::sqrt(3.0);
    const double mid = 0.5 * (a + b);
    const double xg[2] = {mid - kGauss * h, mid + kGauss * h};
    s.estimate.fill(0);
    for (double x : xg) {
      const Overlap o = At([&](std::size_t i) { return Rho(i, x); });
      for (std::size_t k = 0; k < kVolumeMoments; ++k) {
        const double xp = kXPower[k] == 0 ? 1.0 : (kXPower[k] == 1 ? x : x * x);
        s.estimate[k] += 0.5 * h * xp * o.value[kAreaOf[k]];
      }
    }
    // The exact value lies in [lower, upper]; the estimate's distance to the far end bounds its
    // error. Rounding in O (a difference of disk sums) is allowed for on top.
    s.score = 0;
    for (std::size_t k = 0; k < kVolumeMoments; ++k) {
      const double rounding = 1e-13 * h * hi.disk_area * std::pow(2 * extent_, kDegree[k]);
      s.bound[k] =
          std::max(std::abs(s.estimate[k] - lower[k]), std::abs(upper[k] - s.estimate[k])) +
          rounding;
      s.score = std::max(s.score, s.bound[k] / scale_[k]);
    }
    return s;
  }

 private:
  double Rho(std::size_t i, double x) const {
    const double dx = x - spheres_[i].center.x();
    const double r = spheres_[i].radius;
    return dx * dx < r * r ? std::sqrt(r * r - dx * dx) : 0.0;
  }

  template <class RadiusOf>
  Overlap At(RadiusOf radius_of) {
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      disks_[i] = {spheres_[i].center.y(), spheres_[i].center.z(), radius_of(i)};
    }
    return OverlapMoments(disks_, arcs_);
  }

  std::vector<Sphere> spheres_;
  double extent_;
  VolumeMoments scale_;
  std::vector<Disk> disks_;
  std::vector<Arc> arcs_;
};

// A closed interval, for propagating the moment bounds.
struct Interval {
  double lo;
  double hi;
  static Interval Around(double v, double e) { return {v - e, v + e}; }
  double Radius(double about) const { return std::max(hi - about, about - lo); }
};
Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
Interval operator-(Interval a, Interval b) { return {a.lo - b.hi, a.hi - b.lo}; }
Interval operator*(Interval a, Interval b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
Interval operator/(Interval a, Interval b) {
  if (!(b.lo > 0)) {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  return a * Interval{1 / b.hi, 1 / b.lo};
}

struct Assembled {
  double volume;
  Vec3 centroid;  // relative to the reference point
  Mat3 inertia;
  MassErrorBound error;
};

// Union moments = sphere moments - overlap estimate; bounds propagated by intervals.
Assembled Assemble(const VolumeMoments& spheres, const VolumeMoments& overlap,
                   const VolumeMoments& bound) {
  VolumeMoments m;
  std::array<Interval, kVolumeMoments> iv;
  for (std::size_t k = 0; k < kVolumeMoments; ++k) {
    m[k] = spheres[k] - overlap[k];
    iv[k] = Interval::Around(m[k], bound[k]);
  }
  Assembled out;
  out.volume = m[0];
  const Vec3 first(m[1], m[2], m[3]);
  out.centroid = first / m[0];
  // Second moments about the reference point: XX YY ZZ XY XZ YZ at 4..9.
  const int index[3][3] = {{4, 7, 8}, {7, 5, 9}, {8, 9, 6}};
  const Interval ivc[3] = {iv[1] / iv[0], iv[2] / iv[0], iv[3] / iv[0]};
  Mat3 central;
  Interval central_iv[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const auto k = static_cast<std::size_t>(index[r][c]);
      central(r, c) = m[k] - first[r] * first[c] / m[0];
      central_iv[r][c] = iv[k] - iv[static_cast<std::size_t>(1 + r)] * ivc[c];
    }
  }
  out.inertia = central.trace() * Mat3::Identity() - central;
  out.error.volume = bound[0];
  out.error.centroid = 0;
  for (int r = 0; r < 3; ++r) {
    out.error.centroid = std::max(out.error.centroid, ivc[r].Radius(out.centroid[r]));
  }
  double frobenius = 0;
  double largest = 0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      Interval e;
      if (r == c) {
        const int o1 = (r + 1) % 3, o2 = (r + 2) % 3;
        e = central_iv[o1][o1] + central_iv[o2][o2];
      } else {
        e = Interval{0, 0} - central_iv[r][c];
      }
      const double radius = e.Radius(out.inertia(r, c));
      largest = std::max(largest, radius);
      frobenius += radius * radius;
    }
  }
  out.error.inertia = largest;
  out.error.principal_moments = std::sqrt(frobenius);
  return out;
}

void CheckSpheres(std::span<const Sphere> spheres) {
  if (spheres.empty()) Fail("mass properties: a clump needs at least one sphere");
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    if (!std::isfinite(s.radius) || !(s.radius > 0)) {
      Fail("mass properties: sphere ", i, ": radius = ", s.radius, ": must be finite and > 0");
    }
    if (!s.center.allFinite()) Fail("mass properties: sphere ", i, ": centre is not finite");
  }
}

}  // namespace

MassProperties ComputeMassProperties(std::span<const Sphere> spheres,
                                     const MassPropertiesOptions& options) {
  CheckSpheres(spheres);
  if (!(options.rel_tol > 0 && options.rel_tol <= 0.1)) {
    Fail("mass properties: rel_tol = ", options.rel_tol, ": must be in (0, 0.1]");
  }
  if (options.max_slabs < 1) Fail("mass properties: max_slabs must be >= 1");

  // Coordinates about the reference point p0, the centroid of the spheres counted separately
  // (close to the union's centroid, so the second-moment weights stay small where spheres
  // overlap).
  VolumeMoments sphere_sum{};
  Vec3 weighted = Vec3::Zero();
  double total = 0;
  for (const Sphere& s : spheres) {
    const double v = 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius;
    weighted += v * s.center;
    total += v;
  }
  const Vec3 p0 = weighted / total;
  std::vector<Sphere> local(spheres.begin(), spheres.end());
  double extent = 0;
  for (Sphere& s : local) {
    s.center -= p0;
    extent = std::max(extent, s.center.cwiseAbs().maxCoeff() + s.radius);
  }
  for (const Sphere& s : local) {
    const double v = 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius;
    const Vec3& p = s.center;
    const double q = s.radius * s.radius / 5;
    const VolumeMoments m{v,
                          v * p.x(),
                          v * p.y(),
                          v * p.z(),
                          v * (p.x() * p.x() + q),
                          v * (p.y() * p.y() + q),
                          v * (p.z() * p.z() + q),
                          v * p.x() * p.y(),
                          v * p.x() * p.z(),
                          v * p.y() * p.z()};
    for (std::size_t k = 0; k < kVolumeMoments; ++k) sphere_sum[k] += m[k];
  }

  // x-ranges where two spheres overlap; elsewhere O_w = 0 exactly. Only spheres that overlap
  // another one take part.
  std::vector<std::pair<double, double>> ranges;
  std::vector<bool> overlapping(local.size(), false);
  for (std::size_t i = 0; i < local.size(); ++i) {
    for (std::size_t j = i + 1; j < local.size(); ++j) {
      const Sphere& si = local[i];
      const Sphere& sj = local[j];
      if ((si.center - sj.center).norm() >= si.radius + sj.radius) continue;
      overlapping[i] = overlapping[j] = true;
      const double lo = std::max(si.center.x() - si.radius, sj.center.x() - sj.radius);
      const double hi = std::min(si.center.x() + si.radius, sj.center.x() + sj.radius);
      if (hi > lo) ranges.emplace_back(lo, hi);
    }
  }
  std::sort(ranges.begin(), ranges.end());
  std::vector<std::pair<double, double>> domain;
  for (const auto& r : ranges) {
    if (!domain.empty() && r.first <= domain.back().second) {
      domain.back().second = std::max(domain.back().second, r.second);
    } else {
      domain.push_back(r);
    }
  }
  std::vector<Sphere> involved;
  std::vector<double> breaks;
  for (std::size_t i = 0; i < local.size(); ++i) {
    if (!overlapping[i]) continue;
    const Sphere& s = local[i];
    involved.push_back(s);
    breaks.insert(breaks.end(), {s.center.x() - s.radius, s.center.x(), s.center.x() + s.radius});
  }
  std::sort(breaks.begin(), breaks.end());

  // Size of each moment, to compare slab bounds across moments.
  const double r_eq = 0.5 * EquivalentDiameter(total);
  VolumeMoments scale;
  for (std::size_t k = 0; k < kVolumeMoments; ++k) {
    scale[k] = total * std::pow(r_eq, kDegree[k]) * (kDegree[k] == 2 ? 0.4 : 1.0);
  }
  OverlapIntegrator integrator(involved, extent, scale);
  // A max-heap of slabs by score (std::push_heap / pop_heap keep the worst at the front).
  const auto by_score = [](const Slab& x, const Slab& y) { return x.score < y.score; };
  std::vector<Slab> slabs;
  slabs.reserve(std::min<std::size_t>(options.max_slabs, 4096));
  const auto push = [&](Slab slab) {
    slabs.push_back(slab);
    std::push_heap(slabs.begin(), slabs.end(), by_score);
  };
  for (const auto& [lo, hi] : domain) {
    double a = lo;
    for (double b : breaks) {
      if (b <= a || b >= hi) continue;
      push(integrator.Evaluate(a, b));
      a = b;
    }
    push(integrator.Evaluate(a, hi));
  }

  VolumeMoments overlap{}, bound{};
  Assembled result = Assemble(sphere_sum, overlap, bound);
  while (!slabs.empty()) {
    overlap.fill(0);
    bound.fill(0);
    for (const Slab& slab : slabs) {
      for (std::size_t k = 0; k < kVolumeMoments; ++k) {
        overlap[k] += slab.estimate[k];
        bound[k] += slab.bound[k];
      }
    }
    result = Assemble(sphere_sum, overlap, bound);
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(result.inertia, Eigen::EigenvaluesOnly);
    const double equivalent_radius = 0.5 * EquivalentDiameter(std::max(result.volume, 0.0));
    const bool met =
        result.error.volume <= options.rel_tol * result.volume &&
        result.error.centroid <= options.rel_tol * equivalent_radius &&
        result.error.principal_moments <= options.rel_tol * eig.eigenvalues().cwiseAbs().maxCoeff();
    if (met || slabs.size() >= options.max_slabs) break;
    // Bisect the worst quarter, then check again.
    const std::size_t splits =
        std::min(std::max<std::size_t>(1, slabs.size() / 4), options.max_slabs - slabs.size());
    for (std::size_t n = 0; n < splits; ++n) {
      std::pop_heap(slabs.begin(), slabs.end(), by_score);
      const Slab worst = slabs.back();
      slabs.pop_back();
      const double mid = 0.5 * (worst.a + worst.b);
      push(integrator.Evaluate(worst.a, mid));
      push(integrator.Evaluate(mid, worst.b));
    }
  }

  MassProperties out;
  out.volume = result.volume;
  out.centroid = result.centroid + p0;
  out.inertia = result.inertia;
  out.error = result.error;
  out.slabs = slabs.size();

  const Eigen::SelfAdjointEigenSolver<Mat3> eig(out.inertia);
  out.principal_moments = eig.eigenvalues();
  Mat3 axes = eig.eigenvectors();
  for (int c = 0; c < 2; ++c) {
    Eigen::Index at;
    axes.col(c).cwiseAbs().maxCoeff(&at);
    if (axes(at, c) < 0) axes.col(c) = -axes.col(c);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
  out.principal_axes = axes;
  out.orientation = Quat(axes).normalized();
  return out;
}

double EquivalentDiameter(double volume) { return std::cbrt(6.0 * volume / kPi); }

PreparedTemplate PrepareTemplate(const ClumpTemplate& clump, const MassPropertiesOptions& options) {
  ValidateTemplate(clump, "clump template");
  const MassProperties mp = ComputeMassProperties(clump.spheres, options);
  PreparedTemplate p;
  p.name = clump.name;
  p.volume = mp.volume;
  p.principal_moments = mp.principal_moments;
  p.template_centroid = mp.centroid;
  p.template_orientation = mp.orientation;
  p.error = mp.error;
  const Mat3 to_principal = mp.principal_axes.transpose();
  for (const Sphere& s : clump.spheres) {
    Sphere q{to_principal * (s.center - mp.centroid), s.radius};
    p.bounding_radius = std::max(p.bounding_radius, q.center.norm() + q.radius);
    p.spheres.push_back(q);
  }
  return p;
}

std::vector<PreparedTemplate> PrepareTemplates(const std::vector<ClumpTemplate>& templates,
                                               const MassPropertiesOptions& options) {
  std::vector<PreparedTemplate> out;
  out.reserve(templates.size());
  for (const auto& t : templates) out.push_back(PrepareTemplate(t, options));
  return out;
}

PreparedTemplate Scaled(const PreparedTemplate& prepared, double s) {
  if (!std::isfinite(s) || !(s > 0)) {
    Fail("template '", prepared.name, "': scale factor ", s, " must be finite and > 0");
  }
  PreparedTemplate p = prepared;
  const double s3 = s * s * s;
  const double s5 = s3 * s * s;
  for (Sphere& sphere : p.spheres) {
    sphere.center *= s;
    sphere.radius *= s;
  }
  p.volume *= s3;
  p.principal_moments *= s5;
  p.bounding_radius *= s;
  p.scale *= s;
  p.template_centroid *= s;
  p.error.volume *= s3;
  p.error.centroid *= s;
  p.error.inertia *= s5;
  p.error.principal_moments *= s5;
  return p;
}

}  // namespace seedbed::particles
