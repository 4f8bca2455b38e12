// Free impacts through the single-contact driver (contact/contact_driver.h) against analytic
// answers: Hertz contact time, restitution of Hertz-Mindlin (exact and EDEM mappings) and of the
// linear model, and energy balance of an EEPA impact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "seedbed/contact/contact_driver.h"
#include "tests/unit/contact/contact_fixture.h"

namespace seedbed::contact {
namespace {

SingleContact MakeContact(const std::string& pair, const std::string& bodies) {
  return ReadSingleContact(
      Config::FromString(testing::ContactYaml(pair) + "bodies:\n" + bodies, {}, "impact.yaml"));
}

const std::string kSpheres =
    "  a: {radius: 0.005, material: soil}\n  b: {radius: 0.004, material: soil}\n";
const std::string kOnSteel =
    "  a: {radius: 0.006, material: soil}\n  b: {shape: plane, material: steel}\n";

double EStar(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}

TEST(HertzImpact, ContactTimeIsWithinOnePercentOfTheAnalyticValue) {
  struct Case {
    std::string bodies;
    std::string materials;
    double speed;
    double e_star;
  };
  const double e_soil = 2 * 1.0e6 * 1.28;
  const Case cases[] = {
      {kSpheres, "[soil, soil]", 0.5, EStar(e_soil, 0.28, e_soil, 0.28)},
      {kSpheres, "[soil, soil]", 2.0, EStar(e_soil, 0.28, e_soil, 0.28)},
      {kOnSteel, "[soil, steel]", 1.0, EStar(e_soil, 0.28, 2.0e11, 0.3)},
  };
  for (const Case& c : cases) {
    const SingleContact s = MakeContact(
        "- {materials: " + c.materials + ", model: hertz_mindlin, restitution: 1}", c.bodies);
    const ImpactResult r = RunImpact(s, c.speed);
    ASSERT_TRUE(r.separated);
    const double t_c =
        2.868 * std::pow(s.m_eff * s.m_eff / (s.r_eff * c.e_star * c.e_star * c.speed), 0.2);
    const double error = r.contact_time / t_c - 1;
    std::printf("Hertz contact time %s at %.2g m/s: %.6g s, analytic %.6g s, error %+.4f %%\n",
                c.materials.c_str(), c.speed, r.contact_time, t_c, 100 * error);
    EXPECT_LT(std::abs(error), 0.01);
    EXPECT_NEAR(r.restitution, 1.0, 1e-3);  // elastic
    // Peak force of the elastic impact: (4/3) E* sqrt(R*) d_max^1.5 with the Hertz d_max.
    const double d_max =
        std::pow(15 * s.m_eff * c.speed * c.speed / (16 * c.e_star * std::sqrt(s.r_eff)), 0.4);
    EXPECT_NEAR(r.max_overlap / d_max, 1.0, 1e-3);
  }
}

// The Hertz impact with the EDEM damping in the units L = (m* v^2 / k)^(2/5), T = L / v:
// X'' = -X^1.5 - sqrt(5) |beta| X^0.25 X', from X = 0, X' = 1 (RK4, exit interpolated).
double DimensionlessHertzRestitution(double beta) {
  const double c = std::sqrt(5.0) * std::abs(beta);
  const auto acc = [c](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -xp * std::sqrt(xp) - c * std::pow(xp, 0.25) * v;
  };
  const double h = 1e-4;
  double x = 0, v = 1;
  for (int i = 0; i < 1000000; ++i) {
    const double a1 = acc(x, v), a2 = acc(x + 0.5 * h * v, v + 0.5 * h * a1);
    const double a3 = acc(x + 0.5 * h * (v + 0.5 * h * a1), v + 0.5 * h * a2);
    const double a4 = acc(x + h * (v + 0.5 * h * a2), v + h * a3);
    const double x1 =
        x + h / 6 * (v + 2 * (v + 0.5 * h * a1) + 2 * (v + 0.5 * h * a2) + v + h * a3);
    const double v1 = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    if (i > 0 && x1 <= 0) return -(v + x / (x - x1) * (v1 - v));
    x = x1;
    v = v1;
  }
  return 0;
}

TEST(HertzImpact, EdemDampingGivesTheTargetRestitutionWithinOnePercent) {
  for (int i = 3; i <= 9; ++i) {
    const double e = 0.1 * i;
    const SingleContact s = MakeContact(
        "- {materials: [soil, soil], model: hertz_mindlin, restitution: " + std::to_string(e) + "}",
        kSpheres);
    const double l = std::log(e);
    const double beta = l / std::sqrt(l * l + kPi * kPi);
    const double dimensionless = DimensionlessHertzRestitution(beta);
    const ImpactResult slow = RunImpact(s, 0.2), fast = RunImpact(s, 2.0);
    ASSERT_TRUE(slow.separated && fast.separated);
    std::printf(
        "EDEM damping, beta = ln e / sqrt(ln^2 e + pi^2): target e = %.1f, impact %.5f "
        "(%+.4f %%) at 0.2 m/s, %.5f at 2 m/s; dimensionless equation %.7f\n",
        e, slow.restitution, 100 * (slow.restitution / e - 1), fast.restitution, dimensionless);
    ::testing::Test::RecordProperty("restitution_" + std::to_string(i),
                                    std::to_string(slow.restitution));
    EXPECT_NEAR(slow.restitution / e, 1.0, 0.01);
    EXPECT_NEAR(fast.restitution / e, 1.0, 0.01);
    EXPECT_NEAR(dimensionless / e, 1.0, 1e-5);  // RK4 error at the non-smooth ends
  }
}

TEST(LinearImpact, RestitutionIsExactAndTheContactLastsHalfADampedPeriod) {
  const double k_n = 2.0e4;
  for (const double e : {0.3, 0.55, 0.9}) {
    const SingleContact s = MakeContact(
        "- {materials: [soil, steel], model: linear, restitution: " + std::to_string(e) +
            ", params: {normal_stiffness: 2.0e4}}",
        kOnSteel);
    const ImpactResult r = RunImpact(s, 1.0);
    ASSERT_TRUE(r.separated);
    const double l = std::log(e);
    const double zeta = -l / std::sqrt(l * l + kPi * kPi);
    const double period = kPi / (std::sqrt(k_n / s.m_eff) * std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(r.restitution / e, 1.0, 2e-3);
    EXPECT_NEAR(r.contact_time / period, 1.0, 2e-3);
  }
}

TEST(EepaImpact, KineticEnergyLostEqualsTheWorkAroundTheForceLoop) {
  const SingleContact s =
      MakeContact("- {materials: [soil, soil], model: eepa, restitution: 0.55}", kSpheres);
  const ImpactResult r = RunImpact(s, 1.0);
  ASSERT_TRUE(r.separated);
  double work = 0;  // integral of f_n d(overlap) over the contact, trapezoidal
  for (std::size_t i = 1; i < r.series.size(); ++i) {
    const ForceSample& a = r.series[i - 1];
    const ForceSample& b = r.series[i];
    work += 0.5 * (a.normal_force + b.normal_force) * (b.overlap - a.overlap);
  }
  const double lost = 0.5 * s.m_eff * r.speed * r.speed * (1 - r.restitution * r.restitution);
  std::printf(
      "EEPA impact at 1 m/s: e = %.4f, contact time %.4g s, energy lost %.6g J, loop %.6g J\n",
      r.restitution, r.contact_time, lost, work);
  EXPECT_NEAR(work / lost, 1.0, 5e-3);
  // Plasticity and adhesion dissipate on top of the damping: below the Hertz-Mindlin rebound.
  const SingleContact hm =
      MakeContact("- {materials: [soil, soil], model: hertz_mindlin, restitution: 0.55}", kSpheres);
  EXPECT_LT(r.restitution, RunImpact(hm, 1.0).restitution - 0.1);
}

TEST(EepaImpact, AdhesionHoldsMediumImpactsButNotGentleOrHardOnes) {
  const SingleContact s = MakeContact("- {materials: [soil, soil], model: eepa}", kSpheres);
  // Gentle: d_max stays below the overlap at which the k2 line first reaches f_min (~40 um for
  // these spheres), so the guard leaves no adhesive branch and the rebound, from plasticity and
  // damping alone, does not depend on the speed.
  const ImpactResult gentle = RunImpact(s, 1e-3), gentler = RunImpact(s, 1e-2);
  ASSERT_TRUE(gentle.separated && gentler.separated);
  EXPECT_LT(gentle.max_overlap, 40e-6);
  EXPECT_NEAR(gentle.restitution, gentler.restitution, 1e-3);
  EXPECT_GT(gentle.restitution, 0.05);
  // Medium: the pull-off force holds the spheres together.
  EXPECT_FALSE(RunImpact(s, 0.2).separated);
  // Hard: enough rebound energy to break free.
  EXPECT_TRUE(RunImpact(s, 3.0).separated);
}

}  // namespace
}  // namespace seedbed::contact
