// The example configs in experiments/configs run and show what they claim (paper Tests #1 and #2,
// Table 2 with the fitted defaults).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "experiments/control/experiment.h"
#include "experiments/control/table2.h"
#include "seedbed/core/config.h"

namespace seedbed::experiments {
namespace {

std::string ConfigPath(const std::string& name) {
  return std::string(SEEDBED_SOURCE_DIR) + "/experiments/configs/" + name;
}

RunResult RunFile(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return RunExperiment(Config::LoadFile(ConfigPath(name), overrides)).result;
}

TEST(ExampleConfigs, Test1StartsAboveTheSoilAndHoldsTheBand) {
  const RunResult r = RunFile("test1.yaml");
  EXPECT_LT(r.series.depth_mm.front(), 0);                          // lifted off the seedbed
  EXPECT_GT(r.metrics.contact_time_s, 2);                           // t1
  EXPECT_GT(r.metrics.reach_time_s, r.metrics.contact_time_s + 5);  // t2
  EXPECT_GT(r.metrics.within_band_after_reach_fraction, 0.85);
  // After reaching the set point, a few adjustments rather than continuous motion.
  int moves_after = 0;
  for (std::size_t k = 0; k < r.series.Size(); ++k) {
    moves_after += r.series.time_s[k] > r.metrics.reach_time_s + 4 && r.series.drive_cmd_s[k] != 0;
  }
  EXPECT_GE(moves_after, 1);
  EXPECT_LE(moves_after, 10);
}

TEST(ExampleConfigs, Test2IsLiftedUntilTheForceSettlesAndIgnoresTheSpike) {
  const RunResult r = RunFile("test2.yaml");
  const RunResult plain = RunFile("test2.yaml", {"plant.surrogate.disturbances.sensor.spikes=[]"});
  EXPECT_GT(r.series.force_N.front(), 2500);                        // starts far too deep
  EXPECT_GT(r.series.rod_mm.back(), r.series.rod_mm.front() + 30);  // lifted
  EXPECT_GT(r.metrics.within_band_after_reach_fraction, 0.9);
  // The rod is lifted monotonically until the force settles: no downward moves before reaching.
  for (std::size_t k = 1; k < r.series.Size() && r.series.time_s[k] < r.metrics.reach_time_s; ++k) {
    EXPECT_GE(r.series.rod_mm[k], r.series.rod_mm[k - 1]) << "t = " << r.series.time_s[k];
  }
  // The spike (t = 55 s, 0.2 s) is in the measured force, and changes no rod command.
  const auto k5 = static_cast<std::size_t>(55.1 / 0.025);
  EXPECT_LT(r.series.force_N[k5], plain.series.force_N[k5] - 700);
  EXPECT_EQ(r.series.drive_cmd_s.size(), plain.series.drive_cmd_s.size());
  for (std::size_t k = 0; k < r.series.Size(); ++k) {
    ASSERT_EQ(r.series.drive_cmd_s[k] != 0, plain.series.drive_cmd_s[k] != 0) << "sample " << k;
  }
  for (std::size_t k = k5; k < k5 + 160; ++k) {
    EXPECT_NEAR(r.series.rod_mm[k], plain.series.rod_mm[k], 1e-9);
  }
}

TEST(ExampleConfigs, Fig12AndStepConfigsRun) {
  for (const char* name : {"fig12.yaml", "setpoint_step.yaml"}) {
    Config root = Config::LoadFile(ConfigPath(name));
    const auto runs = ExpandRuns(root);
    EXPECT_GE(runs.size(), 2u) << name;
    for (const Config& c : runs) {
      const RunResult r = RunExperiment(c).result;
      EXPECT_TRUE(std::isfinite(r.metrics.sc_mean_kPa)) << name << " " << r.options.name;
    }
  }
}

TEST(ExampleConfigs, Table2DefaultsReproduceTheConstantDepthRows) {
  // The surrogate defaults are the Table 2 fit: evaluated without fitting, the constant-depth
  // rows land on the paper's values within a few per cent (12 fields per row, as in the fit).
  Config root = Config::LoadFile(ConfigPath("table2.yaml"), {"table2.fit.enabled=false"});
  const Table2Result t = RunTable2(root);
  ASSERT_EQ(t.rows.size(), 10u);
  for (const auto& r : t.rows) {
    if (r.row.force_control) {
      EXPECT_GT(r.moves, 5) << r.row.Name();
      continue;
    }
    EXPECT_NEAR(r.mean_kPa, r.row.paper_mean_kPa, 0.03 * r.row.paper_mean_kPa) << r.row.Name();
    EXPECT_NEAR(r.std_kPa, r.row.paper_std_kPa, 0.08 * r.row.paper_std_kPa) << r.row.Name();
  }
  EXPECT_FALSE(t.fitted);
  EXPECT_NE(Table2Markdown(t).find("| constant depth | 0.95 | 310 |"), std::string::npos);
  const std::string csv = Table2Csv(t);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 11);  // header and ten rows
}

TEST(Table2, FitConvergesToTheSameOffsetFromEitherSide) {
  // One parameter, one short field per row: the objective is deterministic and smooth (common
  // random numbers), so Ceres reaches the same optimum from below and from above.
  auto fit = [](double start) {
    Config root = Config::LoadFile(
        ConfigPath("table2.yaml"),
        {"table2.replicates=1", "run.track_length_m=70", "run.lead_in_m=20",
         "table2.fit.max_iterations=30",
         "table2.fit.parameters=[{key: actuator.linkage.height_at_ref_mm, lower: -100, upper: "
         "0, start: " +
             std::to_string(start) + "}]"});
    return RunTable2(root);
  };
  const Table2Result low = fit(-70), high = fit(-30);
  ASSERT_TRUE(low.fitted && high.fitted);
  EXPECT_NEAR(low.parameters[0].fitted, high.parameters[0].fitted, 0.05);
  EXPECT_LT(low.final_cost, 0.7 * low.initial_cost);
  EXPECT_LT(high.final_cost, 0.7 * high.initial_cost);
  EXPECT_GT(low.parameters[0].fitted, -70);
  EXPECT_LT(high.parameters[0].fitted, -30);
}

}  // namespace
}  // namespace seedbed::experiments
