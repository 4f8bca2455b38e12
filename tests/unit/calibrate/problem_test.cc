// Reading a calibration problem (calibration/calibrate/problem.h): the defaults, and bad input
// stopped with a clear message before any DEM run.
#include "calibration/calibrate/problem.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "calibration/calibrate/calibrate.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::calibration {
namespace {

using io::testing::TempDir;

constexpr const char* kScenario = R"(seed: 1
bed: {length_m: 0.3, width_m: 0.04, depth_m: 0.05}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - {materials: [soil, steel], model: eepa, restitution: 0.45}
    - {materials: [soil, soil], model: eepa, restitution: 0.55, friction: 0.33}
roller: {diameter_m: 0.1}
probes: {count: 4, depth_m: 0.02}
)";

class ProblemTest : public ::testing::Test {
 protected:
  void SetUp() override { Write("scenario.yaml", kScenario); }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_.File(name)) << text;
  }
  Problem Read(const std::string& config) {
    Write("calib.yaml", config);
    return ReadProblem(Config::LoadFile(dir_.File("calib.yaml")), dir_.File("calib.h5"));
  }
  std::string ErrorOf(const std::string& config) {
    try {
      Read(config);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  TempDir dir_;
};

constexpr const char* kTwoParams = R"(
parameters:
  - {name: friction, key: contact.pairs.1.friction, lower: 0.1, upper: 0.8}
  - {name: shear_modulus, key: materials.soil.shear_modulus, lower: 3.0e5, upper: 3.0e6, scale: log}
)";

TEST_F(ProblemTest, DefaultsThePaperCurvesAndTheFiveParameters) {
  const Problem p = Read("scenario: scenario.yaml\nmeasurements: {curves: paper}\n");
  EXPECT_EQ(p.NumObservations(), 30);  // 3 speeds x 5 depths x (SC, Fn0)
  ASSERT_EQ(p.NumParams(), 5);
  // The soil-soil pair is the second entry of contact.pairs.
  EXPECT_EQ(p.params[0].keys[0], "contact.pairs.1.params.surface_energy");
  EXPECT_EQ(p.params[2].keys[0], "materials.soil.shear_modulus");
  EXPECT_EQ(p.params[2].scale, ParameterScale::kLog);
  EXPECT_EQ(p.params[4].keys[0], "contact.pairs.1.rolling_friction");
  EXPECT_EQ(p.measurements.Passes().size(), 15u);
  EXPECT_TRUE(p.ScaleCovariance());  // relative std assumed
  EXPECT_GE(p.budget, p.design.initial_points + 1);
  EXPECT_EQ(p.dem.work_dir, dir_.File("calib.work"));
  const auto o = p.RunOverrides(Eigen::VectorXd::Constant(5, 0.5));
  EXPECT_NE(std::find(o.begin(), o.end(), "contact.pairs.1.friction=0.5"), o.end());
}

TEST_F(ProblemTest, ReadsFieldDataWithSetPoints) {
  Write("field.csv",
        "speed_mps,depth_mm,force_setpoint_N,SC_kPa,SC_std_kPa,Fn0_N\n"
        "0.95,nan,1600,396,4.9,nan\n"
        "0.95,40,nan,300,5,1200\n"
        "0.95,40,nan,310,5,nan\n");
  const Problem p =
      Read(std::string("scenario: scenario.yaml\n") +
           "measurements: {csv: field.csv, setpoint_depths_mm: [60, 20]}\n" + kTwoParams);
  EXPECT_EQ(p.NumObservations(), 4);  // SC, SC + Fn0, SC (a replicate)
  EXPECT_EQ(p.measurements.conditions.size(), 2u);
  // Passes: the depth row's condition, then the set point's speed at each set-point depth.
  const auto passes = p.measurements.Passes();
  ASSERT_EQ(passes.size(), 3u);
  EXPECT_EQ(passes[1].depth_mm, 20);
  EXPECT_FALSE(p.measurements.observations[2].std_given);  // Fn0 without Fn0_std_N
  EXPECT_TRUE(p.ScaleCovariance());
}

TEST_F(ProblemTest, FewerObservationsThanParameters) {
  Write("one.csv", "speed_mps,depth_mm,SC_kPa\n1.0,40,300\n");
  EXPECT_NE(
      ErrorOf(std::string("scenario: scenario.yaml\nmeasurements: {csv: one.csv}\n") + kTwoParams)
          .find("1 observation (" + dir_.File("one.csv") +
                ") for 2 free parameters: need at least as many"),
      std::string::npos);
}

TEST_F(ProblemTest, BoundsMustBeOrdered) {
  const std::string e = ErrorOf(R"(scenario: scenario.yaml
measurements: {curves: paper}
parameters:
  - {name: friction, key: contact.pairs.1.friction, lower: 0.8, upper: 0.8}
)");
  EXPECT_NE(e.find("parameters.0: lower = 0.8 must be below upper = 0.8"), std::string::npos) << e;
  EXPECT_NE(ErrorOf(R"(scenario: scenario.yaml
measurements: {curves: paper}
parameters:
  - {name: g, key: materials.soil.shear_modulus, lower: 0, upper: 1.0e6, scale: log}
)")
                .find("scale log needs lower > 0"),
            std::string::npos);
}

TEST_F(ProblemTest, MissingColumnsAreNamed) {
  Write("nosc.csv", "speed_mps,depth_mm,Fn0_N\n1.0,40,300\n1.0,60,500\n");
  EXPECT_NE(
      ErrorOf(std::string("scenario: scenario.yaml\nmeasurements: {csv: nosc.csv}\n") + kTwoParams)
          .find("missing column 'SC_kPa'"),
      std::string::npos);
  Write("nodepth.csv", "speed_mps,SC_kPa\n1.0,300\n1.0,500\n");
  EXPECT_NE(ErrorOf(std::string("scenario: scenario.yaml\nmeasurements: {csv: nodepth.csv}\n") +
                    kTwoParams)
                .find("missing column 'depth_mm' or 'force_setpoint_N'"),
            std::string::npos);
  Write("both.csv", "speed_mps,depth_mm,force_setpoint_N,SC_kPa\n1.0,40,1000,300\n1,50,nan,1\n");
  EXPECT_NE(ErrorOf(std::string("scenario: scenario.yaml\nmeasurements: {csv: both.csv, "
                                "setpoint_depths_mm: [20, 40]}\n") +
                    kTwoParams)
                .find("both.csv:2: give exactly one of depth_mm and force_setpoint_N"),
            std::string::npos);
  Write("sp.csv", "speed_mps,force_setpoint_N,SC_kPa\n1.0,1000,300\n1,1600,400\n");
  EXPECT_NE(
      ErrorOf(std::string("scenario: scenario.yaml\nmeasurements: {csv: sp.csv}\n") + kTwoParams)
          .find("need at least two depths"),
      std::string::npos);
}

TEST_F(ProblemTest, UnknownParameterKeyPaths) {
  std::string e = ErrorOf(R"(scenario: scenario.yaml
measurements: {curves: paper}
parameters:
  - {name: gamma, key: contact.pairs.1.params.surface_enrgy, lower: 5, upper: 60}
)");
  EXPECT_NE(e.find("contact.pairs.1.params.surface_enrgy"), std::string::npos) << e;
  EXPECT_NE(e.find("parameters (gamma -> contact.pairs.1.params.surface_enrgy)"), std::string::npos)
      << e;
  e = ErrorOf(R"(scenario: scenario.yaml
measurements: {curves: paper}
parameters:
  - {name: mu, key: contact.pairs.7.friction, lower: 0.1, upper: 0.5}
)");
  EXPECT_NE(e.find("'7' is not an index of the sequence"), std::string::npos) << e;
  e = ErrorOf(R"(scenario: scenario.yaml
measurements: {curves: paper}
parameters:
  - {name: mu, key: materials.soil.frictoin, lower: 0.1, upper: 0.5}
)");
  EXPECT_NE(e.find("unknown key 'materials.soil.frictoin'"), std::string::npos) << e;
}

TEST_F(ProblemTest, ValuesTheModelRefusesAtABound) {
  const std::string e = ErrorOf(R"(scenario: scenario.yaml
measurements: {curves: paper}
parameters:
  - {name: lambda, key: contact.pairs.1.params.plasticity_ratio, lower: 0.3, upper: 1.0}
)");
  EXPECT_NE(e.find("upper bound"), std::string::npos) << e;
  EXPECT_NE(e.find("plasticity_ratio"), std::string::npos) << e;
}

TEST_F(ProblemTest, NoRunStartsOnBadInputAndOutputIsNotOverwritten) {
  // A valid problem, but an existing --out without --resume: refused before any job starts.
  const Problem p =
      Read(std::string("scenario: scenario.yaml\nmeasurements: {curves: paper}\n") + kTwoParams);
  std::ofstream(dir_.File("calib.h5")) << "not hdf5";
  auto executor = MakeInProcessExecutor(1);
  try {
    Calibrate(p, dir_.File("calib.h5"), *executor);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("exists: continue it with --resume"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(p.dem.work_dir));
}

}  // namespace
}  // namespace seedbed::calibration
