#include "seedbed/particles/mass_properties.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "seedbed/core/error.h"
#include "seedbed/core/rng.h"
#include "seedbed/particles/clump_template.h"

namespace seedbed::particles {
namespace {

// Exact mass properties per unit density, for comparison.
struct Exact {
  double volume;
  Vec3 centroid;
  Mat3 inertia;
};

double SphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Integrals over x in [x1, x2] of the slices of the sphere (centre c on the axis, radius a):
// slice area A = pi (a^2 - (x - c)^2) and slice moment int y^2 dA = pi rho^4 / 4. The
// integrands are polynomials of degree <= 4, so 3-point Gauss-Legendre is exact.
struct AxialMoments {
  double v = 0, x = 0, xx = 0, yy = 0;
};
AxialMoments SphereSlice(double c, double a, double x1, double x2) {
  AxialMoments m;
  if (x2 <= x1) return m;
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  for (int i = 0; i < 3; ++i) {
    const double x = 0.5 * (x1 + x2) + 0.5 * (x2 - x1) * nodes[i];
    const double w = 0.5 * (x2 - x1) * weights[i];
    const double rho2 = a * a - (x - c) * (x - c);
    const double area = kPi * rho2;
    m.v += w * area;
    m.x += w * x * area;
    m.xx += w * x * x * area;
    m.yy += w * kPi * rho2 * rho2 / 4;
  }
  return m;
}

// Union of sphere R at the origin and sphere r at distance d along +x (|R - r| < d < R + r):
// the lens is the cap of R beyond the radical plane x = h plus the cap of r before it. The
// result is placed at `origin` with the axis along `axis`.
Exact TwoSphereUnion(double big_r, double r, double d, const Vec3& origin, const Vec3& axis) {
  const double h = (d * d + big_r * big_r - r * r) / (2 * d);
  const AxialMoments a = SphereSlice(0, big_r, -big_r, big_r);
  const AxialMoments b = SphereSlice(d, r, d - r, d + r);
  const AxialMoments cap_a = SphereSlice(0, big_r, h, big_r);
  const AxialMoments cap_b = SphereSlice(d, r, d - r, h);
  const double v = a.v + b.v - cap_a.v - cap_b.v;
  const double mx = a.x + b.x - cap_a.x - cap_b.x;
  const double mxx = a.xx + b.xx - cap_a.xx - cap_b.xx;
  const double myy = a.yy + b.yy - cap_a.yy - cap_b.yy;
  const double cx = mx / v;
  const double axial = 2 * myy;                       // about the axis
  const double transverse = mxx - v * cx * cx + myy;  // about a perpendicular axis
  const Vec3 u = axis.normalized();
  Exact e;
  e.volume = v;
  e.centroid = origin + cx * u;
  e.inertia = transverse * Mat3::Identity() + (axial - transverse) * u * u.transpose();
  return e;
}

double MaxAbs(const Mat3& m) { return m.cwiseAbs().maxCoeff(); }

// |computed - exact| within the reported bounds, and the bounds within the tolerance.
void ExpectWithinBounds(const MassProperties& mp, const Exact& e, double rel_tol) {
  EXPECT_LE(std::abs(mp.volume - e.volume), mp.error.volume) << "volume";
  EXPECT_LE((mp.centroid - e.centroid).cwiseAbs().maxCoeff(), mp.error.centroid) << "centroid";
  EXPECT_LE(MaxAbs(mp.inertia - e.inertia), mp.error.inertia) << "inertia";
  const Eigen::SelfAdjointEigenSolver<Mat3> exact_eig(e.inertia);
  EXPECT_LE((mp.principal_moments - exact_eig.eigenvalues()).cwiseAbs().maxCoeff(),
            mp.error.principal_moments)
      << "principal moments";
  EXPECT_LE(mp.error.volume, rel_tol * e.volume);
  EXPECT_LE(mp.error.centroid, rel_tol * 0.5 * EquivalentDiameter(e.volume));
  EXPECT_LE(mp.error.principal_moments, rel_tol * exact_eig.eigenvalues().maxCoeff());
}

TEST(MassProperties, SingleSphereIsExact) {
  const double r = 0.005;
  const std::vector<Sphere> s{{Vec3(0.01, -0.02, 0.003), r}};
  const MassProperties mp = ComputeMassProperties(s);
  const double v = SphereVolume(r);
  EXPECT_DOUBLE_EQ(mp.volume, v);
  EXPECT_TRUE(mp.centroid.isApprox(s[0].center, 1e-14));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.principal_moments[i], 0.4 * v * r * r, 1e-25);
  EXPECT_NEAR(MaxAbs(mp.inertia - 0.4 * v * r * r * Mat3::Identity()), 0, 1e-25);
  EXPECT_EQ(mp.slabs, 0u);
  EXPECT_EQ(mp.error.volume, 0);
}

TEST(MassProperties, DisjointSpheresFollowTheParallelAxisTheorem) {
  const double r1 = 0.005, r2 = 0.003;
  const Vec3 c1(0, 0, 0), c2(0.006, 0.005, -0.002);  // |c2 - c1| = 8.06 mm > 8 mm
  const std::vector<Sphere> s{{c1, r1}, {c2, r2}};
  const MassProperties mp = ComputeMassProperties(s);
  const double v1 = SphereVolume(r1), v2 = SphereVolume(r2);
  const Vec3 c = (v1 * c1 + v2 * c2) / (v1 + v2);
  const auto steiner = [](double v, const Vec3& p) {
    return v * (p.squaredNorm() * Mat3::Identity() - p * p.transpose());
  };
  const Mat3 inertia = 0.4 * v1 * r1 * r1 * Mat3::Identity() + steiner(v1, c1 - c) +
                       0.4 * v2 * r2 * r2 * Mat3::Identity() + steiner(v2, c2 - c);
  EXPECT_DOUBLE_EQ(mp.volume, v1 + v2);
  EXPECT_LT((mp.centroid - c).norm(), 1e-17);
  EXPECT_LT(MaxAbs(mp.inertia - inertia), 1e-14 * MaxAbs(inertia));
  EXPECT_EQ(mp.slabs, 0u);
}

TEST(MassProperties, OverlappingPairMatchesLensClosedForm) {
  struct Case {
    double big_r, r, d;
  };
  const Case cases[] = {{0.005, 0.005, 0.006},     // equal spheres, deep overlap
                        {0.005, 0.005, 0.0095},    // equal spheres, shallow overlap
                        {0.006, 0.004, 0.0085},    // unequal
                        {0.0075, 0.003, 0.006},    // small sphere mostly inside
                        {0.005, 0.0045, 0.0012}};  // nearly concentric
  const Vec3 origins[] = {Vec3(0, 0, 0), Vec3(0.1, -0.2, 0.05)};
  const Vec3 axes[] = {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(1, -2, 0.5)};
  for (const Case& c : cases) {
    // The brief's closed form of the lens volume agrees with the cap integration.
    const double lens = kPi * std::pow(c.big_r + c.r - c.d, 2) *
                        (c.d * c.d + 2 * c.d * c.r - 3 * c.r * c.r + 2 * c.d * c.big_r +
                         6 * c.r * c.big_r - 3 * c.big_r * c.big_r) /
                        (12 * c.d);
    const Exact along_x = TwoSphereUnion(c.big_r, c.r, c.d, Vec3::Zero(), Vec3::UnitX());
    EXPECT_NEAR(along_x.volume, SphereVolume(c.big_r) + SphereVolume(c.r) - lens,
                1e-15 * along_x.volume);
    for (const Vec3& o : origins) {
      for (const Vec3& axis : axes) {
        const Vec3 u = axis.normalized();
        const std::vector<Sphere> s{{o, c.big_r}, {o + c.d * u, c.r}};
        const MassProperties mp = ComputeMassProperties(s);
        SCOPED_TRACE(testing::Message() << "R " << c.big_r << " r " << c.r << " d " << c.d
                                        << " axis " << axis.transpose());
        ExpectWithinBounds(mp, TwoSphereUnion(c.big_r, c.r, c.d, o, u), 1e-4);
        EXPECT_GT(mp.slabs, 0u);
      }
    }
  }
}

TEST(MassProperties, SphereInsideAnotherCountsOnce) {
  const double big_r = 0.006;
  const Vec3 c(0.002, 0.001, -0.003);
  const std::vector<Sphere> s{{c, big_r}, {c + Vec3(0.002, -0.001, 0.0015), 0.0025}};
  const MassProperties mp = ComputeMassProperties(s);
  const double v = SphereVolume(big_r);
  ExpectWithinBounds(mp, {v, c, 0.4 * v * big_r * big_r * Mat3::Identity()}, 1e-4);
  // Identical duplicates are one sphere.
  const std::vector<Sphere> dup{{c, big_r}, {c, big_r}};
  const MassProperties d = ComputeMassProperties(dup);
  ExpectWithinBounds(d, {v, c, 0.4 * v * big_r * big_r * Mat3::Identity()}, 1e-4);
}

TEST(MassProperties, BoundHoldsWhenTheWorkLimitStopsEarly) {
  const std::vector<Sphere> s{{Vec3::Zero(), 0.005}, {Vec3(0.007, 0, 0), 0.004}};
  const Exact e = TwoSphereUnion(0.005, 0.004, 0.007, Vec3::Zero(), Vec3::UnitX());
  for (std::size_t limit : {1u, 4u, 16u, 64u}) {
    const MassProperties mp = ComputeMassProperties(s, {.rel_tol = 1e-6, .max_slabs = limit});
    EXPECT_LE(mp.slabs, limit + 1);
    EXPECT_LE(std::abs(mp.volume - e.volume), mp.error.volume);
    EXPECT_LE((mp.centroid - e.centroid).cwiseAbs().maxCoeff(), mp.error.centroid);
    EXPECT_LE(MaxAbs(mp.inertia - e.inertia), mp.error.inertia);
    EXPECT_GT(mp.error.volume, 1e-6 * e.volume);  // the tolerance was not reached
    if (limit == 1) {
      // Not vacuous: within two orders of magnitude of the actual error.
      EXPECT_LT(mp.error.volume, 100 * std::abs(mp.volume - e.volume));
    }
  }
}

TEST(MassProperties, BoundHoldsForRandomPairsAndTriples) {
  Rng rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const double big_r = rng.Uniform(0.003, 0.0075);
    const double r = rng.Uniform(0.003, big_r);
    const double d = rng.Uniform(big_r - r + 1e-4, big_r + r - 1e-4);
    const Vec3 u = Vec3(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const Vec3 o(rng.Uniform(-0.01, 0.01), rng.Uniform(-0.01, 0.01), rng.Uniform(-0.01, 0.01));
    const std::vector<Sphere> s{{o, big_r}, {o + d * u, r}};
    const MassProperties mp =
        ComputeMassProperties(s, {.max_slabs = 2 + static_cast<std::size_t>(trial % 7)});
    const Exact e = TwoSphereUnion(big_r, r, d, o, u);
    SCOPED_TRACE(trial);
    EXPECT_LE(std::abs(mp.volume - e.volume), mp.error.volume);
    EXPECT_LE((mp.centroid - e.centroid).cwiseAbs().maxCoeff(), mp.error.centroid);
    EXPECT_LE(MaxAbs(mp.inertia - e.inertia), mp.error.inertia);
  }
  for (int trial = 0; trial < 8; ++trial) {
    std::vector<Sphere> s{{Vec3::Zero(), rng.Uniform(0.003, 0.0075)}};
    for (int k = 0; k < 2; ++k) {
      const Sphere& prev = s.back();
      const double r = rng.Uniform(0.003, 0.0075);
      const Vec3 u = Vec3(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
      s.push_back({prev.center + rng.Uniform(0.3, 0.95) * (prev.radius + r) * u, r});
    }
    const MassProperties coarse = ComputeMassProperties(s, {.max_slabs = 6});
    const MassProperties fine = ComputeMassProperties(s, {.rel_tol = 1e-4});
    SCOPED_TRACE(trial);
    EXPECT_LE(std::abs(coarse.volume - fine.volume), coarse.error.volume + fine.error.volume);
    EXPECT_LE((coarse.centroid - fine.centroid).cwiseAbs().maxCoeff(),
              coarse.error.centroid + fine.error.centroid);
    EXPECT_LE(MaxAbs(coarse.inertia - fine.inertia), coarse.error.inertia + fine.error.inertia);
  }
}

// Brute force: midpoint rule over a fine grid, independent of the slab method.
Exact GridEstimate(const std::vector<Sphere>& spheres, int n) {
  Vec3 lo = spheres[0].center, hi = spheres[0].center;
  for (const Sphere& s : spheres) {
    lo = lo.cwiseMin(s.center - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.center + Vec3::Constant(s.radius));
  }
  const Vec3 h = (hi - lo) / n;
  const double dv = h.prod();
  double v = 0;
  Vec3 m = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const Vec3 p = lo + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        bool inside = false;
        for (const Sphere& s : spheres)
          inside = inside || (p - s.center).squaredNorm() < s.radius * s.radius;
        if (!inside) continue;
        v += dv;
        m += dv * p;
        second += dv * p * p.transpose();
      }
    }
  }
  const Vec3 c = m / v;
  const Mat3 central = second - v * c * c.transpose();
  return {v, c, central.trace() * Mat3::Identity() - central};
}

TEST(MassProperties, DefaultTemplatesAgreeWithBruteForceAndAcrossTolerances) {
  for (const ClumpTemplate& t : DefaultTemplates()) {
    SCOPED_TRACE(t.name);
    const MassProperties coarse = ComputeMassProperties(t.spheres, {.rel_tol = 1e-2});
    const MassProperties fine = ComputeMassProperties(t.spheres, {.rel_tol = 1e-4});
    // Both are guaranteed, so they must be consistent with each other.
    EXPECT_LE(std::abs(coarse.volume - fine.volume), coarse.error.volume + fine.error.volume);
    EXPECT_LE((coarse.centroid - fine.centroid).cwiseAbs().maxCoeff(),
              coarse.error.centroid + fine.error.centroid);
    EXPECT_LE(MaxAbs(coarse.inertia - fine.inertia), coarse.error.inertia + fine.error.inertia);
    EXPECT_LE(fine.error.volume, 1e-4 * fine.volume);
    // An independent 120^3 grid agrees to its own (much coarser) accuracy.
    const Exact grid = GridEstimate(t.spheres, 120);
    EXPECT_NEAR(fine.volume, grid.volume, 2e-3 * fine.volume);
    EXPECT_LT((fine.centroid - grid.centroid).norm(), 2e-3 * 0.5 * EquivalentDiameter(fine.volume));
    EXPECT_LT(MaxAbs(fine.inertia - grid.inertia), 5e-3 * fine.principal_moments.maxCoeff());
    // Overlaps are counted once: the union is smaller than the sum of the spheres.
    double sum = 0;
    for (const Sphere& s : t.spheres) sum += SphereVolume(s.radius);
    if (t.spheres.size() > 1) {
      EXPECT_LT(fine.volume, sum - 100 * fine.error.volume);
    }
  }
}

TEST(MassProperties, FiveSphereTemplateTo1e4IsCheap) {
  const ClumpTemplate* compact = nullptr;
  for (const auto& t : DefaultTemplates()) {
    if (t.spheres.size() == 5) compact = &t;
  }
  ASSERT_NE(compact, nullptr);
  const MassProperties mp = ComputeMassProperties(compact->spheres, {.rel_tol = 1e-4});
  EXPECT_LE(mp.error.volume, 1e-4 * mp.volume);
  EXPECT_LE(mp.error.principal_moments, 1e-4 * mp.principal_moments.maxCoeff());
  // Work, not wall time (the machine is shared): measured 15043 slabs, about 0.1 s on one core.
  EXPECT_LT(mp.slabs, 30000u);
}

TEST(MassProperties, InvariantUnderRotationAndTranslation) {
  const ClumpTemplate& t = DefaultTemplates().at(3);
  const MassPropertiesOptions tol{.rel_tol = 1e-3};
  const MassProperties base = ComputeMassProperties(t.spheres, tol);
  Rng rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Quat q = Quat(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const Vec3 shift(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    std::vector<Sphere> moved = t.spheres;
    for (Sphere& s : moved) s.center = q * s.center + shift;
    const MassProperties mp = ComputeMassProperties(moved, tol);
    EXPECT_LE(std::abs(mp.volume - base.volume), mp.error.volume + base.error.volume);
    EXPECT_LE((mp.centroid - (q * base.centroid + shift)).cwiseAbs().maxCoeff(),
              mp.error.centroid + base.error.centroid + 1e-15);
    EXPECT_LE((mp.principal_moments - base.principal_moments).cwiseAbs().maxCoeff(),
              mp.error.principal_moments + base.error.principal_moments);
  }
}

TEST(MassProperties, PrincipalAxesAreARightHandedRotationThatDiagonalises) {
  for (const ClumpTemplate& t : DefaultTemplates()) {
    SCOPED_TRACE(t.name);
    const MassProperties mp = ComputeMassProperties(t.spheres, {.rel_tol = 1e-3});
    const Mat3& r = mp.principal_axes;
    EXPECT_LT(MaxAbs(r.transpose() * r - Mat3::Identity()), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    const Mat3 diag = r.transpose() * mp.inertia * r;
    EXPECT_LT(MaxAbs(diag - Mat3(mp.principal_moments.asDiagonal())),
              1e-12 * mp.principal_moments.maxCoeff());
    EXPECT_LE(mp.principal_moments[0], mp.principal_moments[1]);
    EXPECT_LE(mp.principal_moments[1], mp.principal_moments[2]);
    EXPECT_LT(MaxAbs(mp.orientation.toRotationMatrix() - r), 1e-12);
    for (int c = 0; c < 2; ++c) {
      Eigen::Index at;
      r.col(c).cwiseAbs().maxCoeff(&at);
      EXPECT_GT(r(at, c), 0);
    }
  }
}

TEST(MassProperties, PreparedTemplateIsInItsPrincipalFrame) {
  for (const ClumpTemplate& t : DefaultTemplates()) {
    SCOPED_TRACE(t.name);
    const PreparedTemplate p = PrepareTemplate(t, {.rel_tol = 1e-3});
    const MassProperties again = ComputeMassProperties(p.spheres, {.rel_tol = 1e-3});
    EXPECT_LE(again.centroid.cwiseAbs().maxCoeff(),
              again.error.centroid + p.error.centroid + 1e-15);
    EXPECT_LE(MaxAbs(again.inertia - Mat3(p.principal_moments.asDiagonal())),
              again.error.inertia + p.error.principal_moments);
    EXPECT_LE(std::abs(again.volume - p.volume), again.error.volume + p.error.volume);
    // The recorded pose maps the principal frame back onto the template.
    double bounding = 0;
    for (std::size_t i = 0; i < t.spheres.size(); ++i) {
      const Vec3 back = p.template_orientation * p.spheres[i].center + p.template_centroid;
      EXPECT_LT((back - t.spheres[i].center).norm(), 1e-15);
      EXPECT_EQ(p.spheres[i].radius, t.spheres[i].radius);
      bounding = std::max(bounding, p.spheres[i].center.norm() + p.spheres[i].radius);
    }
    EXPECT_DOUBLE_EQ(p.bounding_radius, bounding);
  }
}

TEST(MassProperties, ScalingIsExact) {
  const ClumpTemplate& t = DefaultTemplates().at(2);
  const PreparedTemplate p = PrepareTemplate(t);
  const double s = 1.37;
  const PreparedTemplate q = Scaled(p, s);
  EXPECT_DOUBLE_EQ(q.volume, p.volume * s * s * s);
  EXPECT_TRUE(q.principal_moments.isApprox(p.principal_moments * std::pow(s, 5), 1e-15));
  EXPECT_DOUBLE_EQ(q.bounding_radius, p.bounding_radius * s);
  EXPECT_DOUBLE_EQ(q.scale, s);
  EXPECT_DOUBLE_EQ(q.spheres[1].radius, p.spheres[1].radius * s);
  EXPECT_TRUE(q.spheres[1].center.isApprox(p.spheres[1].center * s, 1e-15));
  // Same as preparing the scaled template from scratch, within both bounds.
  ClumpTemplate big = t;
  for (Sphere& sphere : big.spheres) {
    sphere.center *= s;
    sphere.radius *= s;
  }
  const PreparedTemplate direct = PrepareTemplate(big);
  EXPECT_LE(std::abs(direct.volume - q.volume), direct.error.volume + q.error.volume);
  EXPECT_LE((direct.principal_moments - q.principal_moments).cwiseAbs().maxCoeff(),
            direct.error.principal_moments + q.error.principal_moments);
  EXPECT_THROW(Scaled(p, 0.0), Error);
  EXPECT_THROW(Scaled(p, -1.0), Error);
  EXPECT_THROW(Scaled(p, std::nan("")), Error);
}

TEST(MassProperties, RejectsBadInput) {
  EXPECT_THROW(ComputeMassProperties(std::vector<Sphere>{}), Error);
  EXPECT_THROW(ComputeMassProperties(std::vector<Sphere>{{Vec3::Zero(), 0.0}}), Error);
  EXPECT_THROW(ComputeMassProperties(std::vector<Sphere>{{Vec3::Zero(), -0.001}}), Error);
  EXPECT_THROW(ComputeMassProperties(std::vector<Sphere>{{Vec3::Zero(), std::nan("")}}), Error);
  EXPECT_THROW(ComputeMassProperties(std::vector<Sphere>{{Vec3(0, std::nan(""), 0), 0.001}}),
               Error);
  const std::vector<Sphere> ok{{Vec3::Zero(), 0.001}};
  EXPECT_THROW(ComputeMassProperties(ok, {.rel_tol = 0}), Error);
  EXPECT_THROW(ComputeMassProperties(ok, {.rel_tol = 0.5}), Error);
  try {
    PrepareTemplate({"bad", {{Vec3::Zero(), 0.001}, {Vec3::Zero(), -2.0}}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(
        std::string(e.what()).find("clump template ('bad'): sphere 1: radius = -2: must be > 0"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace seedbed::particles
