// Bad input through the `seedbed run` binary: exit status 2 (seedbed::Error, never 3 = internal
// error) with "error: <message naming the item>" on stderr, and no earlier result destroyed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/fixtures/run_seedbed.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::cli {
namespace {

using io::testing::TempDir;
using seedbed::testing::CommandResult;
using seedbed::testing::ReadText;
using seedbed::testing::RunSeedbed;
using seedbed::testing::WriteText;

// Two soil spheres (r = 5 and 3 mm) on the floor of a 0.10 x 0.08 m slice, periodic in y.
constexpr const char* kConfig = R"(seed: 1
domain: {min: [0, 0, -0.01], max: [0.1, 0.08, 0.2], periodic: y}
time_step: {dt: 5.0e-5}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - {materials: [soil, soil], model: linear, params: {normal_stiffness: 1000}}
    - {materials: [soil, steel], model: linear, params: {normal_stiffness: 1000}}
particles:
  import: {file: spheres.csv}
geometry:
  - {name: bin, type: box, min: [0, 0, 0], max: [0.1, 0.08, 0.2], material: steel}
run: {steps: 40}
output: {file: out/run.h5, checkpoint_interval_s: 0.001, keep_checkpoint: true}
)";

class RunErrors : public ::testing::Test {
 protected:
  RunErrors() {
    WriteText(dir_.File("run.yaml"), kConfig);
    WriteText(dir_.File("spheres.csv"),
              "x_m,y_m,z_m,radius_m\n0.03,0.04,0.005,0.005\n0.07,0.04,0.003,0.003\n");
  }
  CommandResult Run(std::vector<std::string> extra) {
    std::vector<std::string> args = {"run", "run.yaml"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunSeedbed(args, dir_.path(), dir_.path());
  }
  // Exit status 2 and the line "error: <message>" on stderr.
  void ExpectError(const CommandResult& r, const std::string& message) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("error: " + message + "\n"), std::string::npos) << r.err;
  }
  std::filesystem::path Output() const { return dir_.path() / "out" / "run.h5"; }

  TempDir dir_;
};

TEST_F(RunErrors, TheConfigAsWrittenRuns) {
  const CommandResult r = Run({});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 spheres (2 clumps), 40 steps"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(Output()));
}

TEST_F(RunErrors, UnknownKeyWithTheSuggestionAndNoOutputFile) {
  ExpectError(Run({"--set", "collision.skn=0.001"}),
              "run.yaml: unknown key 'collision.skn' (did you mean 'collision.skin'?)");
  ExpectError(Run({"--set", "run.step=10"}),
              "run.yaml: unknown key 'run.step' (did you mean 'run.steps'?)");
  EXPECT_FALSE(std::filesystem::exists(Output()));
}

TEST_F(RunErrors, NegativeRadiusInTheImportedCsv) {
  WriteText(dir_.File("spheres.csv"),
            "x_m,y_m,z_m,radius_m\n0.03,0.04,0.005,0.005\n0.07,0.04,0.003,-0.003\n");
  ExpectError(Run({}), "spheres.csv:3: radius_m = -0.003: must be > 0");
}

TEST_F(RunErrors, NaNInAConfigValue) {
  ExpectError(Run({"--set", "gravity=[0, 0, .nan]"}),
              "run.yaml: gravity = nan: must be a finite number");
  ExpectError(Run({"--set", "output.checkpoint_interval_s=.nan"}),
              "run.yaml: output.checkpoint_interval_s = nan: must be a finite number");
}

TEST_F(RunErrors, TimeStepAboveTheStableLimitNamesTheRayleighTimeAndTheSmallestSphere) {
  const CommandResult r = Run({"--set", "time_step.dt=1e-3"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: run.yaml: time_step.dt = 0.001 s is above the stable limit"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the Rayleigh time 0.0005210755088 s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of the smallest sphere, r = 3 mm of 'soil'"), std::string::npos) << r.err;
}

TEST_F(RunErrors, ResumeFromATruncatedCheckpointLeavesTheEarlierResultsAlone) {
  ASSERT_EQ(Run({}).exit_code, 0);
  const std::filesystem::path checkpoint = dir_.path() / "out" / "run.checkpoint.h5";
  ASSERT_TRUE(std::filesystem::exists(checkpoint));
  std::filesystem::resize_file(checkpoint, std::filesystem::file_size(checkpoint) / 2);
  const std::string output_before = ReadText(Output());
  const std::string checkpoint_before = ReadText(checkpoint);

  const CommandResult r = Run({"--resume", "--set", "run.steps=80"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: out/run.checkpoint.h5: not an HDF5 file or truncated"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(ReadText(Output()), output_before);
  EXPECT_EQ(ReadText(checkpoint), checkpoint_before);
}

TEST_F(RunErrors, UnknownContactModelOrMaterial) {
  ExpectError(Run({"--set", "contact.pairs.0.model=eepaa"}),
              "run.yaml: contact.pairs.0.model = eepaa: unknown contact model (known: eepa, "
              "hertz_mindlin, linear)");
  ExpectError(
      Run({"--set", "contact.pairs.1.materials=[soil, stel]"}),
      "run.yaml: contact.pairs.1.materials.1 = stel: unknown material (known: soil, steel)");
  ExpectError(Run({"--set", "geometry.0.material=iron"}),
              "unknown material 'iron' (known: soil, steel)");
}

TEST_F(RunErrors, PeriodicSliceTooNarrowForTheClumps) {
  const CommandResult r =
      Run({"--set",
           "particles={generate: {min: [0, 0, 0.01], max: [0.1, 0.1, 0.1], count: 3, "
           "templates: [elongated], scale: {distribution: fixed, value: 1.5}}}",
           "--set", "domain.max=[0.1, 0.05, 0.2]"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: periodic length 0.05 m along"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is too short for these clumps"), std::string::npos) << r.err;
}

TEST_F(RunErrors, GeometryMaterialWithoutAContactPair) {
  ExpectError(
      Run({"--set", "materials.rubber={density: 1100, youngs_modulus: 1.0e7, poisson_ratio: 0.45}",
           "--set", "geometry.0.material=rubber"}),
      "no contact law for materials 'soil' and 'rubber', which meet in this scene (add a "
      "contact.pairs entry)");
}

}  // namespace
}  // namespace seedbed::cli
