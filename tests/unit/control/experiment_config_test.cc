#include <gtest/gtest.h>

#include "experiments/control/experiment.h"
#include "seedbed/core/config.h"
#include "seedbed/core/error.h"

namespace seedbed::experiments {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    BuildExperiment(Config::FromString(yaml, {}, "exp.yaml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ExperimentConfig, DefaultsBuildAFuzzyRunOnTheSurrogate) {
  Experiment ex = BuildExperiment(Config::FromString("run: {setpoint_N: 1600}\n"));
  EXPECT_EQ(ex.controller->Name(), "fuzzy");
  EXPECT_EQ(ex.plant->Name(), "surrogate");
  EXPECT_DOUBLE_EQ(ex.run.SetpointAt(100), 1600);
  EXPECT_DOUBLE_EQ(ex.controller->SamplePeriod_s(), 0.025);
}

TEST(ExperimentConfig, BadConfigsAreNamed) {
  const std::string unknown_plant = ErrorOf("run: {setpoint_N: 1000}\nplant: {type: dme}\n");
  EXPECT_NE(unknown_plant.find("plant.type = dme: unknown plant (known: dem, surrogate)"),
            std::string::npos)
      << unknown_plant;
  const std::string period =
      ErrorOf("run: {setpoint_N: 1000}\ncontroller:\n  fuzzy:\n    statistics: {period_s: 1.99}\n");
  EXPECT_NE(period.find("controller.fuzzy.statistics"), std::string::npos) << period;
  EXPECT_NE(period.find("not a whole multiple"), std::string::npos) << period;
  const std::string empty_rules =
      ErrorOf("run: {setpoint_N: 1000}\ncontroller:\n  fuzzy:\n    rules: []\n");
  EXPECT_NE(empty_rules.find("controller.fuzzy.rules: the rule table is empty"), std::string::npos)
      << empty_rules;
  const std::string no_setpoint = ErrorOf("controller: {type: fuzzy}\n");
  EXPECT_NE(no_setpoint.find("needs a set point"), std::string::npos) << no_setpoint;
  const std::string typo = ErrorOf("run: {setpoint_N: 1000, sped_mps: 1}\n");
  EXPECT_NE(typo.find("unknown key 'run.sped_mps'"), std::string::npos) << typo;
  const std::string plant_typo =
      ErrorOf("run: {setpoint_N: 1000}\nplant:\n  surrogate:\n    force_lag: 0.1\n");
  EXPECT_NE(plant_typo.find("unknown key 'plant.surrogate.force_lag'"), std::string::npos)
      << plant_typo;
  const std::string rod = ErrorOf("run: {setpoint_N: 1000, initial_rod_mm: 500}\n");
  EXPECT_NE(rod.find("run.initial_rod_mm = 500: outside the rod limits"), std::string::npos) << rod;
  const std::string both =
      ErrorOf("run: {setpoint_N: 1000, setpoint: [{time_s: 0, setpoint_N: 100}]}\n");
  EXPECT_NE(both.find("either setpoint_N or setpoint"), std::string::npos) << both;
  const std::string lead = ErrorOf("run: {setpoint_N: 1000, lead_in_m: 200}\n");
  EXPECT_NE(lead.find("lead_in_m = 200"), std::string::npos) << lead;
}

TEST(ExperimentConfig, SetpointSchedule) {
  Experiment ex = BuildExperiment(Config::FromString(
      "run:\n  setpoint: [{time_s: 0, setpoint_N: 1600}, {time_s: 30, setpoint_N: 2200}]\n"));
  EXPECT_DOUBLE_EQ(ex.run.SetpointAt(0.025), 1600);
  EXPECT_DOUBLE_EQ(ex.run.SetpointAt(29.99), 1600);
  EXPECT_DOUBLE_EQ(ex.run.SetpointAt(30), 2200);
  EXPECT_NE(ErrorOf("run:\n  setpoint: [{time_s: 5, setpoint_N: 1}, {time_s: 5, setpoint_N: 2}]\n")
                .find("increasing time_s"),
            std::string::npos);
}

TEST(ExperimentConfig, RunsListMergesOverTheBase) {
  Config root = Config::FromString(
      "run: {speed_mps: 0.95, setpoint_N: 1000}\n"
      "runs:\n"
      "  - run: {name: a}\n"
      "  - run: {name: b, speed_mps: 1.3}\n"
      "    controller: {type: constant}\n",
      {}, "multi.yaml");
  auto runs = ExpandRuns(root);
  ASSERT_EQ(runs.size(), 2u);
  Experiment a = BuildExperiment(runs[0]);
  Experiment b = BuildExperiment(runs[1]);
  EXPECT_EQ(a.run.name, "a");
  EXPECT_DOUBLE_EQ(a.run.speed_mps, 0.95);
  EXPECT_EQ(a.controller->Name(), "fuzzy");
  EXPECT_DOUBLE_EQ(b.run.speed_mps, 1.3);
  EXPECT_EQ(b.controller->Name(), "constant");
  EXPECT_THROW(ExpandRuns(Config::FromString("runs:\n  - run: {speed_mps: 1}\n")), Error);
  EXPECT_THROW(ExpandRuns(Config::FromString("runs:\n  - run: {name: x}\n  - run: {name: x}\n")),
               Error);
}

}  // namespace
}  // namespace seedbed::experiments
