// EEPA normal force (plugins/eepa/eepa_kernel.h): every branch and transition, and the values of
// dp, f_min, dmin, kadh and the force, against numbers computed here from SPEC section 3 with
// plain arithmetic (never with the kernel's helpers).
#include "plugins/eepa/eepa_kernel.h"

#include <gtest/gtest.h>

#include <cmath>

namespace seedbed::contact::kernel {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// Two 10 mm soil spheres with the paper's parameters (SPEC sections 2-3).
struct Soil {
  double youngs = 2 * 1.0e6 * (1 + 0.28);                  // E = 2 G (1 + nu)
  double e_star = 1.0 / (2 * (1 - 0.28 * 0.28) / youngs);  // two equal materials
  double radius = 0.005;
  double r_star = radius / 2;
  double k1 = 4.0 / 3.0 * e_star * std::sqrt(r_star);  // n = 1.5
  double k2 = k1 / (1 - 0.7);
  double gamma = 30;
};

EepaParams<double> Params(const Soil& s, double f0 = 0, double gamma = 30, double lambda = 0.7,
                          double n = 1.5, double chi = 5,
                          EepaAdhesion adhesion = EepaAdhesion::kSurfaceEnergy, double k_adh = 0,
                          EepaContactRadius radius = EepaContactRadius::kIntersection) {
  return MakeEepaParams(s.e_star, n, lambda, chi, f0, gamma, k_adh, adhesion, radius);
}

struct Step {
  EepaNormalResult<double> r;
  EepaHistory<double> h;
};

class EepaTest : public ::testing::Test {
 protected:
  Step At(double delta) {
    Step s;
    s.r = EepaNormal(p_, EepaK1(p_, soil_.r_star), delta, soil_.radius, soil_.radius, soil_.r_star,
                     h_);
    s.h = h_;
    return s;
  }
  Soil soil_;
  EepaParams<double> p_ = Params(soil_);
  EepaHistory<double> h_;
};

// Hand values for delta_max = 0.2 mm between the two spheres.
struct Expected {
  double d_max = 2e-4;
  double dp = std::pow(0.7, 1 / 1.5) * 2e-4;  // dp^n = lambda_p d_max^n
  // Equal spheres intersect in their mid-plane: a^2 = R^2 - (R - dp/2)^2.
  double a;
  double f_min;
  double d_min;
  double k_adh;
  explicit Expected(const Soil& s) {
    a = std::sqrt(s.radius * s.radius - std::pow(s.radius - dp / 2, 2));
    f_min = -1.5 * kPiD * s.gamma * a;
    d_min = std::pow(std::pow(dp, 1.5) + f_min / s.k2, 1 / 1.5);
    k_adh = -f_min / std::pow(d_min, 5);
  }
};

TEST_F(EepaTest, FirstTouchIsVirginLoadingAndSetsPlasticOverlapAndAdhesion) {
  const Expected x(soil_);
  const Step s = At(x.d_max);
  EXPECT_EQ(s.r.branch, kEepaLoading);
  EXPECT_NEAR(s.r.force, soil_.k1 * std::pow(x.d_max, 1.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.h.delta_max, x.d_max);
  EXPECT_NEAR(std::pow(s.h.delta_p_n, 1 / 1.5), x.dp, 1e-15);
  EXPECT_NEAR(s.h.k_adh / x.k_adh, 1.0, 1e-9);
  // The numbers themselves, for the record (k1 = 92592.59 N/m^1.5, k2 = 308642.0 N/m^1.5).
  EXPECT_NEAR(x.dp, 1.576747e-4, 1e-10);
  EXPECT_NEAR(x.a, 8.843971e-4, 1e-10);
  EXPECT_NEAR(x.f_min, -0.1250287, 1e-7);
  EXPECT_NEAR(x.d_min, 1.353582e-4, 1e-10);
  EXPECT_NEAR(x.k_adh / 2.751605e18, 1.0, 1e-6);

  const EepaAdhesionState<double> adh = EepaAdhesionFor(p_, soil_.k2, x.d_max, s.h.delta_p_n,
                                                        soil_.radius, soil_.radius, soil_.r_star);
  EXPECT_NEAR(adh.contact_radius / x.a, 1.0, 1e-12);
  EXPECT_NEAR(adh.f_min / x.f_min, 1.0, 1e-12);
  EXPECT_NEAR(adh.delta_min / x.d_min, 1.0, 1e-12);
  EXPECT_NEAR(adh.k_adh / x.k_adh, 1.0, 1e-9);
}

TEST_F(EepaTest, UnloadingFollowsTheK2LineWithoutChangingHistory) {
  const Expected x(soil_);
  At(x.d_max);
  const EepaHistory<double> before = h_;
  const double d = 1.7e-4;
  const Step s = At(d);
  EXPECT_EQ(s.r.branch, kEepaUnloading);
  EXPECT_NEAR(s.r.force, soil_.k2 * (std::pow(d, 1.5) - std::pow(x.dp, 1.5)), 1e-12);
  EXPECT_NEAR(s.r.coulomb_load, s.r.force + x.k_adh * std::pow(d, 5), 1e-9);
  EXPECT_EQ(s.h.delta_max, before.delta_max);
  EXPECT_EQ(s.h.delta_p_n, before.delta_p_n);
  EXPECT_EQ(s.h.k_adh, before.k_adh);
}

TEST_F(EepaTest, AdhesiveBranchBelowDeltaMinMeetsK2LineAtFmin) {
  const Expected x(soil_);
  At(x.d_max);
  const double d = 1.0e-4;
  const Step s = At(d);
  EXPECT_EQ(s.r.branch, kEepaAdhesive);
  EXPECT_NEAR(s.r.force, -x.k_adh * std::pow(d, 5), 1e-12);
  EXPECT_EQ(s.r.coulomb_load, 0.0);
  // Both branches give f_min at dmin: the force is continuous there.
  const Step above = At(x.d_min * (1 + 1e-9));
  const Step below = At(x.d_min * (1 - 1e-9));
  EXPECT_EQ(above.r.branch, kEepaUnloading);
  EXPECT_EQ(below.r.branch, kEepaAdhesive);
  EXPECT_NEAR(above.r.force, x.f_min, 1e-8);
  EXPECT_NEAR(below.r.force, x.f_min, 1e-8);
}

TEST_F(EepaTest, MostAttractiveForceOnUnloadingIsFminAtDeltaMin) {
  const Expected x(soil_);
  At(x.d_max);
  double lowest = 0, where = 0;
  constexpr int kSteps = 40000;
  for (int i = 1; i <= kSteps; ++i) {
    const double d = x.d_max * (1 - static_cast<double>(i) / kSteps);
    if (d <= 0) break;
    const Step s = At(d);
    if (s.r.force < lowest) lowest = s.r.force, where = d;
  }
  // On a grid of step h the minimum is within h/2 of dmin, where the slope is ~5400 N/m.
  EXPECT_NEAR(lowest / x.f_min, 1.0, 2e-4);
  EXPECT_NEAR(where, x.d_min, x.d_max / kSteps);
}

TEST_F(EepaTest, ReloadingClimbsK2AndRejoinsTheVirginCurveAtDeltaMax) {
  const Expected x(soil_);
  At(x.d_max);
  At(0.5e-4);  // deep into the adhesive branch
  EXPECT_EQ(At(1.2e-4).r.branch, kEepaAdhesive);
  const Step reload = At(1.9e-4);
  EXPECT_EQ(reload.r.branch, kEepaUnloading);
  EXPECT_NEAR(reload.r.force, soil_.k2 * (std::pow(1.9e-4, 1.5) - std::pow(x.dp, 1.5)), 1e-12);
  const Step just_below = At(x.d_max * (1 - 1e-10));
  EXPECT_EQ(just_below.r.branch, kEepaUnloading);
  EXPECT_NEAR(just_below.r.force, soil_.k1 * std::pow(x.d_max, 1.5), 1e-9);
  const double d = 2.4e-4;
  const Step beyond = At(d);
  EXPECT_EQ(beyond.r.branch, kEepaLoading);
  EXPECT_NEAR(beyond.r.force, soil_.k1 * std::pow(d, 1.5), 1e-12);
  EXPECT_DOUBLE_EQ(beyond.h.delta_max, d);
  // New plastic overlap, new (larger) adhesion.
  const double dp = std::pow(0.7, 1 / 1.5) * d;
  const double a = std::sqrt(soil_.radius * soil_.radius - std::pow(soil_.radius - dp / 2, 2));
  const double f_min = -1.5 * kPiD * 30 * a;
  const double d_min = std::pow(std::pow(dp, 1.5) + f_min / soil_.k2, 1 / 1.5);
  EXPECT_NEAR(beyond.h.k_adh / (-f_min / std::pow(d_min, 5)), 1.0, 1e-9);
  EXPECT_LT(f_min, x.f_min);
}

TEST_F(EepaTest, GuardSwitchesAdhesionOffWhileTheK2LineCannotReachFmin) {
  // For d_max = 1 um, dp^n < |f_min| / k2: no positive dmin, so kadh = 0.
  const double d_max = 1e-6;
  const double dp = std::pow(0.7, 1 / 1.5) * d_max;
  const double a = std::sqrt(soil_.radius * soil_.radius - std::pow(soil_.radius - dp / 2, 2));
  ASSERT_LT(std::pow(dp, 1.5) - 1.5 * kPiD * 30 * a / soil_.k2, 0);
  At(d_max);
  EXPECT_EQ(h_.k_adh, 0.0);
  const Step s = At(0.5 * dp);
  EXPECT_EQ(s.r.branch, kEepaAdhesive);
  EXPECT_EQ(s.r.force, 0.0);
}

TEST_F(EepaTest, GuardSwitchesAdhesionOffWhenFminIsAboveF0) {
  p_ = Params(soil_, /*f0=*/-0.5);
  At(2e-4);  // f_min = -0.126 N > f0
  EXPECT_EQ(h_.k_adh, 0.0);
  const Step s = At(1e-4);
  EXPECT_EQ(s.r.branch, kEepaAdhesive);
  EXPECT_DOUBLE_EQ(s.r.force, -0.5);
}

TEST_F(EepaTest, PullOffForceShiftsEveryBranch) {
  const double f0 = -0.02;
  p_ = Params(soil_, f0);
  const double d_max = 2e-4;
  const Step load = At(d_max);
  EXPECT_NEAR(load.r.force, f0 + soil_.k1 * std::pow(d_max, 1.5), 1e-12);
  const double dp = std::pow(0.7, 1 / 1.5) * d_max;
  const double a = std::sqrt(soil_.radius * soil_.radius - std::pow(soil_.radius - dp / 2, 2));
  const double f_min = -1.5 * kPiD * 30 * a;
  const double d_min = std::pow(std::pow(dp, 1.5) + (f_min - f0) / soil_.k2, 1 / 1.5);
  const double k_adh = (f0 - f_min) / std::pow(d_min, 5);
  EXPECT_NEAR(h_.k_adh / k_adh, 1.0, 1e-9);
  const Step unload = At(1.7e-4);
  EXPECT_NEAR(unload.r.force, f0 + soil_.k2 * (std::pow(1.7e-4, 1.5) - std::pow(dp, 1.5)), 1e-12);
  EXPECT_NEAR(unload.r.coulomb_load, unload.r.force + k_adh * std::pow(1.7e-4, 5) - f0, 1e-9);
  const Step adhesive = At(0.8e-4);
  EXPECT_NEAR(adhesive.r.force, f0 - k_adh * std::pow(0.8e-4, 5), 1e-12);
}

TEST_F(EepaTest, ContactRadiusVariantUsesSqrtRStarDeltaMax) {
  p_ = Params(soil_, 0, 30, 0.7, 1.5, 5, EepaAdhesion::kSurfaceEnergy, 0,
              EepaContactRadius::kSqrtRDeltaMax);
  const double d_max = 2e-4;
  At(d_max);
  const double f_min = -1.5 * kPiD * 30 * std::sqrt(soil_.r_star * d_max);
  const double dp_n = 0.7 * std::pow(d_max, 1.5);
  const double d_min = std::pow(dp_n + f_min / soil_.k2, 1 / 1.5);
  EXPECT_NEAR(h_.k_adh / (-f_min / std::pow(d_min, 5)), 1.0, 1e-9);
}

TEST_F(EepaTest, DirectModeUsesTheGivenAdhesiveStiffness) {
  const double k_adh = 1e17;  // N/m^5
  p_ = Params(soil_, 0, 0, 0.7, 1.5, 5, EepaAdhesion::kDirect, k_adh);
  At(2e-4);
  EXPECT_EQ(h_.k_adh, k_adh);
  const Step s = At(0.9e-4);
  EXPECT_EQ(s.r.branch, kEepaAdhesive);
  EXPECT_NEAR(s.r.force, -k_adh * std::pow(0.9e-4, 5), 1e-12);
}

TEST(EepaGeometry, IntersectionCircleOfUnequalSpheresAndOfAPlane) {
  const double ra = 0.005, rb = 0.003, d = 2e-4;
  const double dist = ra + rb - d;
  const double x = (dist * dist + ra * ra - rb * rb) / (2 * dist);  // law of cosines
  EXPECT_NEAR(IntersectionRadiusSquared(ra, rb, d) / (ra * ra - x * x), 1.0, 1e-9);
  EXPECT_NEAR(IntersectionRadiusSquared(ra, 0.0, d), ra * ra - (ra - d) * (ra - d), 1e-18);
  // Stays accurate where the textbook form cancels: d = 1e-12 m.
  EXPECT_NEAR(IntersectionRadiusSquared(ra, rb, 1e-12) / (2 * ra * rb / (ra + rb) * 1e-12), 1.0,
              1e-9);
}

TEST(EepaGeometry, SpherePlaneAdhesionUsesTheCutCircle) {
  Soil s;
  const EepaParams<double> p = Params(s);
  EepaHistory<double> h;
  const double r = 0.005, d_max = 2e-4;
  const double k1 = EepaK1(p, r);
  EXPECT_NEAR(k1, 4.0 / 3.0 * s.e_star * std::sqrt(r), 1e-9);
  EepaNormal(p, k1, d_max, r, 0.0, r, h);
  const double dp = std::pow(0.7, 1 / 1.5) * d_max;
  const double f_min = -1.5 * kPiD * 30 * std::sqrt(2 * r * dp - dp * dp);
  const double d_min = std::pow(std::pow(dp, 1.5) + f_min / (k1 / 0.3), 1 / 1.5);
  EXPECT_NEAR(h.k_adh / (-f_min / std::pow(d_min, 5)), 1.0, 1e-9);
}

TEST(EepaTangential, StiffnessIsXiTimesTheVirginTangent) {
  Soil s;
  const EepaParams<double> p = Params(s);
  const double d = 1e-4;
  EXPECT_NEAR(EepaTangentialStiffness(p, s.k1, d, 0.2857), 0.2857 * 1.5 * s.k1 * std::sqrt(d),
              1e-9);
  // n = 1: Thakur's k_t = (2/7) k1.
  const EepaParams<double> linear = Params(s, 0, 30, 0.7, 1.0);
  EXPECT_NEAR(EepaTangentialStiffness(linear, 1000.0, d, 2.0 / 7.0), 2000.0 / 7.0, 1e-9);
}

TEST(EepaCycle, DissipatedEnergyEqualsTheLoopArea) {
  Soil s;
  const EepaParams<double> p = Params(s);
  EepaHistory<double> h;
  const double k1 = EepaK1(p, s.r_star);
  const auto force = [&](double d) {
    return EepaNormal(p, k1, d, s.radius, s.radius, s.r_star, h).force;
  };
  // Work done on the contact along 0 -> d_max -> 0, trapezoidal in d.
  const double d_max = 2e-4;
  constexpr int kSteps = 200000;
  double work = 0, f_prev = 0, d_prev = 0;
  for (int i = 1; i <= 2 * kSteps; ++i) {
    const double d = i <= kSteps ? d_max * i / kSteps : d_max * (2 * kSteps - i) / kSteps;
    const double f = d > 0 ? force(d) : 0.0;
    work += 0.5 * (f + f_prev) * (d - d_prev);
    f_prev = f;
    d_prev = d;
  }
  // The loop area from the branch formulas: loading minus what unloading gives back.
  const Expected x(s);
  const double w_load = s.k1 * std::pow(d_max, 2.5) / 2.5;
  const double w_back = s.k2 * ((std::pow(d_max, 2.5) - std::pow(x.d_min, 2.5)) / 2.5 -
                                std::pow(x.dp, 1.5) * (d_max - x.d_min)) -
                        x.k_adh * std::pow(x.d_min, 6) / 6;
  EXPECT_NEAR(work / (w_load - w_back), 1.0, 1e-6);
  EXPECT_GT(w_load - w_back, 0);

  // Unloading into the adhesive branch and reloading up to d_max retraces the same path: a loop
  // below d_max encloses no area.
  double inner = 0;
  f_prev = force(d_max);
  d_prev = d_max;
  for (int i = 1; i <= 2 * kSteps; ++i) {
    const double frac = i <= kSteps ? 1 - 0.8 * i / kSteps : 0.2 + 0.8 * (i - kSteps) / kSteps;
    const double d = d_max * frac;
    const double f = force(d);
    inner += 0.5 * (f + f_prev) * (d - d_prev);
    f_prev = f;
    d_prev = d;
  }
  EXPECT_NEAR(inner, 0.0, 1e-9 * w_load);
}

TEST(EepaDuration, MatchesClosedFormsForHertzAndForLinearLoading) {
  Soil s;
  const double m = 6.8e-4, v = 0.5;
  // lambda_p = 0: the Hertz contact time.
  const EepaParams<double> elastic = Params(s, 0, 0, 0.0);
  const double hertz = 2.868 * std::pow(m * m / (s.r_star * s.e_star * s.e_star * v), 0.2);
  EXPECT_NEAR(EepaImpactDuration(elastic, s.r_star, m, v) / hertz, 1.0, 2e-4);
  // n = 1: a quarter period on k1 and a quarter period on k2.
  const EepaParams<double> linear = Params(s, 0, 0, 0.7, 1.0);
  const double k1 = 4.0 / 3.0 * s.e_star * s.r_star;
  const double t = kPiD / 2 * (std::sqrt(m / k1) + std::sqrt(m * 0.3 / k1));
  EXPECT_NEAR(EepaImpactDuration(linear, s.r_star, m, v) / t, 1.0, 1e-5);
}

}  // namespace
}  // namespace seedbed::contact::kernel
