// `seedbed calibrate` on bad input (issue 6): fewer observations than free parameters, a bound
// with lower >= upper, a missing column. Each stops with a clear message before any DEM run
// starts: non-zero exit, and neither the calibration file nor its work directory exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/fixtures/run_seedbed.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::testing {
namespace {

using io::testing::TempDir;

constexpr const char* kScenario = R"(seed: 1
bed: {length_m: 0.3, width_m: 0.06, depth_m: 0.05}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - {materials: [soil, soil], model: eepa, restitution: 0.55, friction: 0.33}
    - {materials: [soil, steel], model: eepa, restitution: 0.45}
roller: {diameter_m: 0.1}
probes: {count: 4, depth_m: 0.02}
)";

constexpr const char* kTwoParams = R"(parameters:
  - {name: friction, key: contact.pairs.0.friction, lower: 0.1, upper: 0.8}
  - {name: shear_modulus, key: materials.soil.shear_modulus, lower: 3.0e5, upper: 3.0e6, scale: log}
)";

class CalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override { WriteText(dir_.File("scenario.yaml"), kScenario); }
  // Runs `seedbed calibrate calib.yaml --out calib.h5` and checks that nothing ran.
  CommandResult Run(const std::string& config) {
    WriteText(dir_.File("calib.yaml"), config);
    const CommandResult r =
        RunSeedbed({"calibrate", "calib.yaml", "--out", "calib.h5", "--threads", "1"},
                   dir_.File(""), dir_.File(""));
    EXPECT_NE(r.exit_code, 0) << r.out << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_.File("calib.h5")));
    EXPECT_FALSE(std::filesystem::exists(dir_.File("calib.work")));
    return r;
  }
  TempDir dir_;
};

TEST_F(CalibrateCli, FewerObservationsThanParametersStopBeforeAnyRun) {
  WriteText(dir_.File("one.csv"), "speed_mps,depth_mm,SC_kPa\n1.0,40,300\n");
  const CommandResult r =
      Run(std::string("scenario: scenario.yaml\nmeasurements: {csv: one.csv}\n") + kTwoParams);
  EXPECT_NE(r.err.find("1 observation"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("for 2 free parameters: need at least as many observations as parameters"),
            std::string::npos)
      << r.err;
}

TEST_F(CalibrateCli, ABoundWithLowerNotBelowUpperStopsBeforeAnyRun) {
  const CommandResult r = Run(R"(scenario: scenario.yaml
measurements: {curves: paper}
parameters:
  - {name: friction, key: contact.pairs.0.friction, lower: 0.5, upper: 0.2}
)");
  EXPECT_NE(r.err.find("parameters.0: lower = 0.5 must be below upper = 0.2"), std::string::npos)
      << r.err;
}

TEST_F(CalibrateCli, AMissingColumnStopsBeforeAnyRun) {
  WriteText(dir_.File("nosc.csv"), "speed_mps,depth_mm,Fn0_N\n1.0,40,900\n1.0,60,1500\n");
  CommandResult r =
      Run(std::string("scenario: scenario.yaml\nmeasurements: {csv: nosc.csv}\n") + kTwoParams);
  EXPECT_NE(r.err.find("nosc.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing column 'SC_kPa'"), std::string::npos) << r.err;
  WriteText(dir_.File("nodepth.csv"), "speed_mps,SC_kPa\n1.0,300\n1.0,500\n");
  r = Run(std::string("scenario: scenario.yaml\nmeasurements: {csv: nodepth.csv}\n") + kTwoParams);
  EXPECT_NE(r.err.find("missing column 'depth_mm' or 'force_setpoint_N'"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace seedbed::testing
