// The full-contact window t1..t2 of a roller force record (scenario/window.h) on synthetic
// signals with known t0..t3: entry ramps, a noisy plateau, the exit drop, an entry overshoot,
// a clod impact in the plateau, and the records it must refuse.
#include "seedbed/scenario/window.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "seedbed/core/error.h"
#include "tests/fixtures/expect_error.h"

namespace seedbed::scenario {
namespace {

constexpr double kRate = 100;  // Hz, as the recorder samples Fn

// A piecewise-linear force: 0 before t0, up to `level` at t1, `level` until t2, down to 0 at t3,
// plus Gaussian noise of `noise` N on the plateau and ramps (seeded, deterministic).
struct Signal {
  std::vector<double> t, f;
};

Signal Trapezoid(double t0, double t1, double t2, double t3, double level, double noise,
                 double duration = 3.0, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, noise > 0 ? noise : 1);
  Signal s;
  const int n = static_cast<int>(std::lround(duration * kRate)) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i / kRate;
    double f = 0;
    if (t > t0 && t < t1) f = level * (t - t0) / (t1 - t0);
    if (t >= t1 && t <= t2) f = level;
    if (t > t2 && t < t3) f = level * (t3 - t) / (t3 - t2);
    if (f > 0 && noise > 0) f += normal(rng);
    s.t.push_back(t);
    s.f.push_back(f);
  }
  return s;
}

TEST(ContactWindow, RampsAndNoisyPlateauGiveTheKnownWindow) {
  const Signal s = Trapezoid(0.5, 0.8, 2.2, 2.5, 1000, 30);
  const ContactWindow w = DetectContactWindow(s.t, s.f);
  // t0/t3: the first/last sample above 5 % of the top force, 0.015 s inside the true ends.
  EXPECT_NEAR(w.t0, 0.515, 0.02);
  EXPECT_NEAR(w.t3, 2.485, 0.02);
  // t1/t2: the smoothed force enters the 5 % band 15 ms before the knee (+- smoothing).
  EXPECT_NEAR(w.t1, 0.8, 0.04);
  EXPECT_NEAR(w.t2, 2.2, 0.04);
  EXPECT_LT(w.t0, w.t1);
  EXPECT_LT(w.t2, w.t3);
  EXPECT_NEAR(w.level, 1000, 10);
  // Fn0: the mean over t1..t2 is the plateau within a few standard errors (the few ramp samples
  // inside the band pull it down by less than 0.5 %).
  EXPECT_NEAR(w.mean, 1000, 3 * 30 / std::sqrt(w.samples) + 5);
  EXPECT_NEAR(w.std, 30, 10);
  EXPECT_NEAR(w.samples, (w.t2 - w.t1) * kRate + 1, 0.5);
}

TEST(ContactWindow, SharpExitDropEndsTheWindowAtTheDrop) {
  // The roller lifts out: the force falls from 800 N to 0 within one sample at t = 1.9 s.
  const Signal s = Trapezoid(0.3, 0.7, 1.9, 1.905, 800, 20);
  const ContactWindow w = DetectContactWindow(s.t, s.f);
  EXPECT_NEAR(w.t3, 1.9, 0.011);
  // The centred moving average (50 ms) starts to fall half a window before the drop.
  EXPECT_LE(w.t2, 1.9);
  EXPECT_GE(w.t2, 1.9 - 0.035);
  EXPECT_NEAR(w.t1, 0.7, 0.04);
  EXPECT_NEAR(w.mean, 800, 10);
}

TEST(ContactWindow, LargeNoiseWidensTheBandButKeepsTheKnees) {
  // Noise of 20 % of the level: the band is set by band_sigmas * spread / sqrt(7), not by 5 %.
  const Signal s = Trapezoid(0.5, 1.0, 2.0, 2.5, 1000, 200, 3.0, 11);
  const ContactWindow w = DetectContactWindow(s.t, s.f);
  EXPECT_NEAR(w.level, 1000, 60);
  // band ~ 3 x 200 / sqrt(7) = 227 N, i.e. the ramp (2000 N/s) enters it ~0.11 s before t1.
  EXPECT_GT(w.t1, 0.8);
  EXPECT_LT(w.t1, 1.05);
  EXPECT_GT(w.t2, 1.95);
  EXPECT_LT(w.t2, 2.2);
  EXPECT_NEAR(w.std, 200, 60);
}

TEST(ContactWindow, EntryOvershootIsLeftOutOfTheWindow) {
  // The roller hits a ridge on entry: 1.6 x the level at 0.6 s, decaying to the level by 0.9 s.
  Signal s = Trapezoid(0.4, 0.6, 2.4, 2.6, 1000, 10);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const double t = s.t[i];
    if (t >= 0.5 && t < 0.6) s.f[i] = 1600 * (t - 0.4) / 0.2;
    if (t >= 0.6 && t < 0.9) s.f[i] = 1000 + 600 * (0.9 - t) / 0.3;
  }
  const ContactWindow w = DetectContactWindow(s.t, s.f);
  // Within 5 % (50 N) of the level only from t = 0.875 s on (+- smoothing).
  EXPECT_GT(w.t1, 0.84);
  EXPECT_LT(w.t1, 0.92);
  EXPECT_NEAR(w.mean, 1000, 15);
}

TEST(ContactWindow, ClodImpactInThePlateauDoesNotSplitTheWindow) {
  Signal s = Trapezoid(0.5, 0.8, 2.2, 2.5, 1000, 20);
  const std::size_t spike = static_cast<std::size_t>(1.5 * kRate);
  s.f[spike] = 4000;  // one sample, 4 x the level
  const ContactWindow w = DetectContactWindow(s.t, s.f);
  EXPECT_NEAR(w.t1, 0.8, 0.04);
  EXPECT_NEAR(w.t2, 2.2, 0.04);
  // The raw mean keeps the impact: +3000 N / samples.
  const ContactWindow clean = DetectContactWindow(s.t, Trapezoid(0.5, 0.8, 2.2, 2.5, 1000, 20).f);
  EXPECT_NEAR(w.mean - clean.mean, 3000.0 / w.samples, 1.0);
}

TEST(ContactWindow, OptionsMoveTheOnsetAndTheBand) {
  const Signal s = Trapezoid(0.5, 0.8, 2.2, 2.5, 1000, 0);
  WindowOptions o;
  o.onset_fraction = 0.5;  // contact starts when the ramp reaches half the force: 0.65 s
  o.band_fraction = 0.2;   // steady within 20 %: from 0.74 s (0.8 - 0.2 x 0.3 s)
  o.smooth_s = 0;          // no smoothing
  const ContactWindow w = DetectContactWindow(s.t, s.f, o);
  EXPECT_NEAR(w.t0, 0.66, 0.011);
  EXPECT_NEAR(w.t1, 0.74, 0.011);
  EXPECT_NEAR(w.t2, 2.26, 0.011);
  EXPECT_NEAR(w.t3, 2.34, 0.011);
}

TEST(ContactWindow, RecordsWithoutAWindowAreRefused) {
  const std::vector<double> t7 = {0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06};
  EXPECT_ERROR(DetectContactWindow(t7, std::vector<double>(7, 1.0)), "at least 8 force samples");
  const Signal zero = Trapezoid(0.5, 0.8, 2.2, 2.5, 0, 0);
  EXPECT_ERROR(DetectContactWindow(zero.t, zero.f), "never pressed on the soil");
  // A touch of 40 ms in a 0.2 s record: 4 samples above the onset.
  const Signal touch = Trapezoid(0.01, 0.03, 0.04, 0.06, 300, 0, 0.2);
  EXPECT_ERROR(DetectContactWindow(touch.t, touch.f), "the contact lasted only");
  const std::vector<double> t8 = {0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07};
  EXPECT_ERROR(DetectContactWindow(t8, std::vector<double>(7, 1.0)), "at least 8 force samples");
}

// The trend over the window: Fn against the roller's x over the samples in [t1, t2].
struct Travel {
  std::vector<double> t, x, f;
};

// The roller at 1 m/s from x = -0.1 m; f(x) inside the window, `outside` elsewhere.
template <class F>
Travel Along(double duration, F f, double outside) {
  Travel s;
  for (int i = 0; i <= static_cast<int>(std::lround(duration * kRate)); ++i) {
    const double t = i / kRate, x = -0.1 + t;
    s.t.push_back(t);
    s.x.push_back(x);
    s.f.push_back(x >= 0 && x <= 0.5 ? f(x) : outside);
  }
  return s;
}

ContactWindow WindowOver(double t1, double t2) {
  ContactWindow w;
  w.t1 = t1, w.t2 = t2;
  return w;
}

TEST(WindowTrend, LinearRiseGivesItsSlopeAndRise) {
  // Fn = 1000 + 2000 x over x = 0..0.5 m (t = 0.1..0.6 s): mean 1500 N, rise 1000 N.
  const Travel s = Along(
      0.8, [](double x) { return 1000 + 2000 * x; }, 9e9);
  const WindowTrend tr = TrendOverWindow(s.t, s.x, s.f, WindowOver(0.1, 0.6));
  EXPECT_NEAR(tr.slope, 2000, 1e-6);
  EXPECT_NEAR(tr.travel, 0.5, 1e-12);
  EXPECT_NEAR(tr.rise, 1000.0 / 1500, 1e-9);
  EXPECT_GT(tr.rise, kSteadyRise);
}

TEST(WindowTrend, NoisyPlateauIsSteadyWithinItsStandardError) {
  // 51 samples of white noise of sigma 300 N on 3000 N over 0.5 m: the slope's standard error
  // is 300 / sqrt(51 * 0.5^2 / 12) = 291 N/m, a rise of 4.9 %. Over 200 draws the rise lies
  // within 3 of its own standard errors in all but a few, and that error is about 4.9 %.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 300);
  int outside = 0;
  double se_sum = 0;
  for (int draw = 0; draw < 200; ++draw) {
    const Travel s = Along(
        0.8, [&](double) { return 3000 + noise(rng); }, 0);
    const WindowTrend tr = TrendOverWindow(s.t, s.x, s.f, WindowOver(0.1, 0.6));
    EXPECT_NEAR(tr.travel, 0.5, 1e-12);
    if (std::abs(tr.rise) > 3 * tr.rise_se) ++outside;
    se_sum += tr.rise_se;
  }
  EXPECT_LE(outside, 3);  // 0.27 % of 200 expected for Gaussian noise without correlation
  EXPECT_NEAR(se_sum / 200, 0.049, 0.006);
}

TEST(WindowTrend, CorrelatedNoiseWidensTheStandardError) {
  // The same noise averaged over 5 consecutive samples (sigma kept at 300 N): the rise scatters
  // more than white-noise statistics say, and the lag-1 correction widens rise_se to match.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 300);
  double var = 0, se = 0;
  const int draws = 200;
  for (int draw = 0; draw < draws; ++draw) {
    std::vector<double> white(90);
    for (double& v : white) v = noise(rng);
    int i = 0;
    const Travel s = Along(
        0.8,
        [&](double) {
          double m = 0;
          for (int k = 0; k < 5; ++k) m += white[i + k];
          ++i;
          return 3000 + m / std::sqrt(5.0);
        },
        0);
    const WindowTrend tr = TrendOverWindow(s.t, s.x, s.f, WindowOver(0.1, 0.6));
    var += tr.rise * tr.rise;
    se += tr.rise_se;
  }
  const double sd = std::sqrt(var / draws), mean_se = se / draws;
  EXPECT_GT(sd, 0.07);  // well above the white-noise 4.9 %
  EXPECT_NEAR(mean_se / sd, 1.0, 0.3);
}

TEST(WindowTrend, FallingForceAndSamplesOutsideTheWindow) {
  // A fall inside the window; the samples outside (1e9 N) must not count.
  const Travel s = Along(
      0.8, [](double x) { return 5000 - 4000 * x; }, 1e9);
  const WindowTrend tr = TrendOverWindow(s.t, s.x, s.f, WindowOver(0.1, 0.6));
  EXPECT_NEAR(tr.slope, -4000, 1e-6);
  EXPECT_NEAR(tr.rise, -4000 * 0.5 / 4000, 1e-9);
}

TEST(WindowTrend, StandingRollerAndBadRecords) {
  const std::vector<double> t = {0, 0.01, 0.02, 0.03}, x(4, 0.2), f = {1, 2, 3, 4};
  const WindowTrend tr = TrendOverWindow(t, x, f, WindowOver(0, 0.03));
  EXPECT_EQ(tr.slope, 0);
  EXPECT_EQ(tr.rise, 0);
  EXPECT_ERROR(TrendOverWindow(t, std::vector<double>(3, 0.0), f, WindowOver(0, 0.03)),
               "differ in length");
}

}  // namespace
}  // namespace seedbed::scenario
