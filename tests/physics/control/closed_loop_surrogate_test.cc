// Closed loop on the surrogate plant: the controller holds the force, beats constant depth on a
// disturbed field, is deterministic, and ignores a short force spike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "experiments/control/experiment.h"
#include "seedbed/core/config.h"

namespace seedbed::experiments {
namespace {

// Fields stated in full, so that the tests do not move with the defaults. The field mapping is
// close to the Table 2 fit; kCalm has small slow disturbances (for step responses), kRough adds
// large slow depth changes (ground profile and slope steps) that force control can follow.
const char* const kMapping = R"(
actuator:
  linkage: {height_at_ref_mm: -50}
plant:
  type: surrogate
  surrogate:
    force_lag_s: 0.15
    field: {strength_factor: 1.1, depth_scale: 0.7, speed_sensitivity: 2.0}
    disturbances:
      sensor: {noise_N: 100}
      penetrometer: {relative_std: 0.05}
)";
const char* const kCalm = R"(
      ground: {std_mm: 1, correlation_m: 30}
      slope: {std_mm: 0}
      loose_soil: {std_mm: 1, correlation_m: 10}
      strength: {std: 0.03, correlation_m: 20}
)";
const char* const kRough = R"(
      ground: {std_mm: 8, correlation_m: 40}
      slope: {std_mm: 8, mean_spacing_m: 40, transition_m: 3}
      loose_soil: {std_mm: 3, correlation_m: 10}
      strength: {std: 0.03, correlation_m: 20}
)";

RunResult RunField(const char* field, const std::string& extra,
                   const std::vector<std::string>& overrides = {}) {
  Config c = Config::FromString(std::string(kMapping) + field + extra, overrides, "test.yaml");
  return RunExperiment(c).result;
}

// 1 s moving average of the measured force.
std::vector<double> MovingAverage(const std::vector<double>& x, std::size_t window) {
  std::vector<double> out(x.size());
  double sum = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sum += x[k];
    if (k >= window) sum -= x[k - window];
    out[k] = sum / static_cast<double>(std::min(k + 1, window));
  }
  return out;
}

// First time from which the averaged force stays within band of the set point until `until`.
double SettledFrom(const RunResult& r, double from, double until, double band) {
  const auto avg = MovingAverage(r.series.force_N, 40);
  double settled = NAN;
  for (std::size_t k = 0; k < avg.size(); ++k) {
    const double t = r.series.time_s[k];
    if (t < from || t > until) continue;
    const bool inside = std::abs(avg[k] - r.series.setpoint_N[k]) <= band;
    if (!inside) {
      settled = NAN;
    } else if (std::isnan(settled)) {
      settled = t;
    }
  }
  return settled;
}

class SetpointStep : public testing::TestWithParam<std::string> {};

TEST_P(SetpointStep, ForceSettlesWithin300NAndStaysThere) {
  // 160 m at 0.95 m/s = 168 s; F0 1600 N, then 2200 N from t = 80 s.
  for (int seed : {1, 2, 3}) {
    const RunResult r =
        RunField(kCalm,
                 "run:\n  speed_mps: 0.95\n  track_length_m: 160\n  initial_rod_mm: 285\n"
                 "  setpoint: [{time_s: 0, setpoint_N: 1600}, {time_s: 80, setpoint_N: 2200}]\n"
                 "controller: {type: " +
                     GetParam() + "}\n",
                 {"run.seed=" + std::to_string(seed)});
    const double first = SettledFrom(r, 0, 79.9, 300);
    const double second = SettledFrom(r, 80, 1e9, 300);
    EXPECT_LE(first, 15) << GetParam() << " seed " << seed;
    EXPECT_LE(second, 80 + 15) << GetParam() << " seed " << seed;
    // Raw samples (with 100 N sensor noise) in the band once settled.
    std::size_t n = 0, inside = 0;
    for (std::size_t k = 0; k < r.series.Size(); ++k) {
      const double t = r.series.time_s[k];
      if (t < 15 || (t >= 80 && t < 95)) continue;
      ++n;
      inside += std::abs(r.series.force_N[k] - r.series.setpoint_N[k]) <= 300;
    }
    EXPECT_GT(static_cast<double>(inside) / static_cast<double>(n), 0.95)
        << GetParam() << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Controllers, SetpointStep, testing::Values("fuzzy", "pid"));

TEST(ClosedLoop, ConstantDepthIsLessUniformThanForceControlOnTheSameField) {
  double cv_fc = 0, cv_cd = 0;
  const std::vector<int> seeds = {4, 5, 6, 7, 8};
  for (int seed : seeds) {
    const std::string run =
        "run:\n  speed_mps: 0.95\n  track_length_m: 130\n  lead_in_m: 30\n"
        "  seed: " +
        std::to_string(seed) + "\n";
    const RunResult fc = RunField(kRough, run + "  setpoint_N: 1000\n  initial_rod_mm: 285\n");
    // Constant depth at the force-controlled run's mean rod position over the measured track.
    double z = 0;
    int n = 0;
    for (std::size_t k = 0; k < fc.series.Size(); ++k) {
      if (fc.series.travel_m[k] < 30) continue;
      z += fc.series.rod_mm[k];
      ++n;
    }
    z /= n;
    const RunResult cd = RunField(kRough, run + "  initial_rod_mm: " + std::to_string(z) +
                                              "\ncontroller: {type: constant}\n");
    EXPECT_GT(cd.metrics.sc_cv_percent, fc.metrics.sc_cv_percent)
        << "seed " << seed << ": constant " << cd.metrics.sc_cv_percent << " %, force control "
        << fc.metrics.sc_cv_percent << " %";
    EXPECT_NEAR(cd.metrics.sc_mean_kPa, fc.metrics.sc_mean_kPa, 0.1 * fc.metrics.sc_mean_kPa);
    EXPECT_EQ(cd.metrics.rod_travel_mm, 0);
    EXPECT_GT(fc.metrics.rod_travel_mm, 0);
    cv_fc += fc.metrics.sc_cv_percent;
    cv_cd += cd.metrics.sc_cv_percent;
  }
  EXPECT_GT(cv_cd, 1.4 * cv_fc) << "mean std/mean: constant " << cv_cd / seeds.size()
                                << " %, force control " << cv_fc / seeds.size() << " %";
}

TEST(ClosedLoop, SameSeedSameResultOtherSeedOtherResult) {
  const std::string run = "run: {speed_mps: 1.3, setpoint_N: 2200, track_length_m: 60}\n";
  const RunResult a = RunField(kRough, run, {"run.seed=11"});
  const RunResult b = RunField(kRough, run, {"run.seed=11"});
  const RunResult c = RunField(kRough, run, {"run.seed=12"});
  ASSERT_EQ(a.series.Size(), b.series.Size());
  EXPECT_EQ(a.series.force_N, b.series.force_N);
  EXPECT_EQ(a.series.rod_mm, b.series.rod_mm);
  EXPECT_EQ(a.series.label, b.series.label);
  EXPECT_EQ(a.series.c0_s, b.series.c0_s);
  EXPECT_EQ(a.reading_sc_kPa, b.reading_sc_kPa);
  EXPECT_NE(a.series.force_N, c.series.force_N);
  EXPECT_NE(a.reading_sc_kPa, c.reading_sc_kPa);
}

TEST(ClosedLoop, AShortForceSpikeDoesNotMoveTheRoller) {
  // A 0.2 s drop of 800 N in the measured force (Test #2, time t5), once settled.
  const std::string run =
      "run: {speed_mps: 0.95, setpoint_N: 1000, track_length_m: 60, initial_rod_mm: 285}\n";
  for (int seed : {1, 2, 3, 4}) {
    const std::string s = "run.seed=" + std::to_string(seed);
    const RunResult plain = RunField(kCalm, run, {s});
    const RunResult spiked =
        RunField(kCalm, run,
                 {s,
                  "plant.surrogate.disturbances.sensor.spikes=[{time_s: 40.05, "
                  "duration_s: 0.2, force_N: -800}]"});
    const auto k0 = static_cast<std::size_t>(40.05 / 0.025);
    EXPECT_LT(spiked.series.force_N[k0 + 2], plain.series.force_N[k0 + 2] - 700);
    // Moves are decided at the same samples, and the rod ends where it would have.
    for (std::size_t k = 0; k < plain.series.Size(); ++k) {
      EXPECT_EQ(plain.series.drive_cmd_s[k] != 0, spiked.series.drive_cmd_s[k] != 0)
          << "seed " << seed << " sample " << k;
    }
    double max_dz = 0;
    for (std::size_t k = 0; k < plain.series.Size(); ++k) {
      max_dz = std::max(max_dz, std::abs(plain.series.rod_mm[k] - spiked.series.rod_mm[k]));
    }
    EXPECT_LT(max_dz, 1.0) << "seed " << seed;
  }
}

TEST(ClosedLoop, RollerAboveTheSoilIsDrivenDown) {
  // Test #1 start: the roller 15 mm above the nominal surface, force only sensor noise.
  const RunResult r = RunField(
      kCalm, "run: {speed_mps: 1.3, setpoint_N: 2200, track_length_m: 100, initial_rod_mm: 350}\n");
  EXPECT_LT(r.series.depth_mm.front(), 0);
  EXPECT_LT(std::abs(r.series.true_force_N.front()), 1e-9);
  EXPECT_GT(r.metrics.contact_time_s, 0);
  EXPECT_LT(r.series.rod_mm.back(), 350 - 30);  // went deeper (z shorter)
  EXPECT_GT(r.metrics.reach_time_s, r.metrics.contact_time_s);
  EXPECT_GT(r.metrics.within_band_after_reach_fraction, 0.9);
}

}  // namespace
}  // namespace seedbed::experiments
