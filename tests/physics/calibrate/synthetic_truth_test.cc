// Synthetic truth for `seedbed calibrate` (calibration/calibrate/calibrate.h): observations made
// by the simulator itself at a hidden parameter value (the roller-soil friction, which Fn0
// follows strongly even on a tiny bed), on a tiny scenario, must be recovered by
// the whole pipeline (Latin-hypercube DEM runs, surrogates, least squares, confirmation and
// refinement) within the uncertainty it reports. The stopped-and-resumed path is exercised too:
// the first invocation stops after a few DEM runs, the second resumes without repeating them, and
// a third on the finished file reuses every DEM run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "calibration/calibrate/calibrate.h"
#include "seedbed/core/config.h"
#include "seedbed/io/csv.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/bed.h"
#include "seedbed/scenario/compaction.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::calibration {
namespace {

using io::testing::TempDir;

// A 0.3 x 0.06 x 0.03 m periodic slice of about 130 clods, an 80 mm roller and two shallow, fast
// probes: a bed in a few seconds, a pass in a few.
constexpr const char* kScenarioTail = R"(
bed:
  length_m: 0.3
  width_m: 0.06
  depth_m: 0.03
  fill:
    batch_height_m: 0.04
    batch_time_s: 0.06
    scale: {distribution: uniform, min: 1.0, max: 1.3}
  settle: {max_time_s: 0.3, speed_mps: 0.03, check_interval_s: 0.02}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - materials: [soil, soil]
      model: eepa
      restitution: 0.55
      friction: 0.33
      rolling_friction: 0.15
      params: {surface_energy: 30, plasticity_ratio: 0.7}
    - materials: [soil, steel]
      model: eepa
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
roller: {diameter_m: 0.08, approach_m: 0.005, lift_speed_mps: 0.5}
probes: {count: 2, depth_m: 0.012, speed_mps: 0.5, clearance_m: 0.005, settle_s: 0.02}
)";

constexpr double kSpeed = 1.4, kDepth = 12;
constexpr double kTruth = 0.45;  // the hidden roller-soil friction (not a design point)

// Counts the jobs a calibration starts (beds are DEM runs), running them in this process.
class CountingExecutor final : public Executor {
 public:
  CountingExecutor() : inner_(MakeInProcessExecutor(1)) {}
  std::string Describe() const override { return inner_->Describe(); }
  int Slots() const override { return inner_->Slots(); }
  int Running() const override { return inner_->Running(); }
  void Start(int ticket, const DemJob& job) override {
    (job.kind == DemJob::Kind::kBed ? beds : passes) += 1;
    inner_->Start(ticket, job);
  }
  std::pair<int, JobOutcome> Wait() override { return inner_->Wait(); }
  int beds = 0, passes = 0;

 private:
  std::unique_ptr<Executor> inner_;
};

TEST(CalibrateSyntheticTruth, RecoversAHiddenFrictionWithinItsUncertaintyAndResumes) {
  TempDir dir;
  const std::string scenario = dir.File("scenario.yaml");
  std::ofstream(scenario) << "seed: 5" << kScenarioTail;

  // The "field": the simulator at the hidden value, with the overrides a calibration run uses.
  const std::vector<std::string> truth{"output.snapshot_interval_s=0",
                                       "contact.pairs.1.friction=" + io::FormatDouble(kTruth)};
  const Config truth_config = Config::LoadFile(scenario, truth);
  scenario::MakeBed(truth_config, dir.File("truth_bed.h5"), false);
  const scenario::CompactionResult measured = scenario::RunCompaction(
      truth_config, dir.File("truth_bed.h5"), kSpeed, kDepth, dir.File("truth_pass.h5"), false);
  ASSERT_GT(measured.Fn0_N, 0);
  // Stds of the order of the DEM's own scatter on a bed this small (each run is its own bed and
  // pass): 15 % of Fn0; SC of two shallow probes is mostly scatter: one probe meets a clod or
  // misses it, 0 to about 40 kPa from bed to bed whatever the friction.
  const double fn0_std = 0.15 * measured.Fn0_N;
  const double sc_std = std::max(0.5 * measured.SC_kPa, 20.0);
  std::ofstream(dir.File("field.csv"))
      << "speed_mps,depth_mm,SC_kPa,SC_std_kPa,Fn0_N,Fn0_std_N\n"
      << kSpeed << "," << kDepth << "," << io::FormatDouble(measured.SC_kPa) << ","
      << io::FormatDouble(sc_std) << "," << io::FormatDouble(measured.Fn0_N) << ","
      << io::FormatDouble(fn0_std) << "\n";
  std::ofstream(dir.File("calibrate.yaml")) << R"(scenario: scenario.yaml
measurements: {csv: field.csv}
parameters:
  - {name: roller_friction, key: contact.pairs.1.friction, lower: 0.1, upper: 0.9}
design: {initial_points: 4, seed: 3}
refine: {points: 2, max_rounds: 1}
budget: {dem_runs: 8}
dem: {threads: 1}
output: {plots: none}
)";
  const std::string out = dir.File("calib.h5");
  const Problem problem = ReadProblem(Config::LoadFile(dir.File("calibrate.yaml")), out);
  ASSERT_EQ(problem.NumParams(), 1);
  ASSERT_EQ(problem.NumObservations(), 2);
  EXPECT_FALSE(problem.ScaleCovariance());  // every std given: the covariance is absolute

  // 1. Stopped after three DEM runs (as a batch job out of time would be).
  CountingExecutor first;
  CalibrateOptions stop_early;
  stop_early.max_new_runs = 3;
  const CalibrationResult stopped = Calibrate(problem, out, first, stop_early);
  EXPECT_FALSE(stopped.complete);
  EXPECT_EQ(first.beds, 3);
  EXPECT_EQ(stopped.dem_runs, 3);
  EXPECT_EQ(io::H5File::OpenRead(out).Attribute<std::string>("status"), "stopped");
  // Without --resume an existing file is refused.
  EXPECT_THROW(Calibrate(problem, out, first), Error);

  // 2. Resumed: the three finished runs are not repeated.
  CountingExecutor second;
  CalibrateOptions resume;
  resume.resume = true;
  const CalibrationResult r = Calibrate(problem, out, second, resume);
  ASSERT_TRUE(r.complete);
  std::cout << r.Summary(problem);
  EXPECT_EQ(second.beds, r.dem_runs - 3);
  EXPECT_LE(r.dem_runs, problem.budget);
  EXPECT_GE(r.dem_runs, problem.design.initial_points + 1);

  // The hidden value is recovered within the reported uncertainty, and that uncertainty says
  // something (the data pin the friction down to well under the range).
  ASSERT_EQ(r.theta.size(), 1);
  const double g = r.theta(0), sd = r.identifiability.std(0);
  ASSERT_TRUE(std::isfinite(sd));
  EXPECT_GT(sd, 0);
  EXPECT_LT(r.identifiability.std_unit(0), 0.25) << r.identifiability.report;
  EXPECT_LT(std::abs(g - kTruth), 3 * sd)
      << "calibrated " << g << " +- " << sd << ", truth " << kTruth << "\n"
      << r.Summary(problem);
  // The surrogates' cross-validation is reported, in the summary and the file.
  ASSERT_EQ(r.surrogates.size(), 2u);
  EXPECT_TRUE(std::isfinite(r.surrogates[1].loo_rmse));
  EXPECT_NE(r.Summary(problem).find("leave-one-out"), std::string::npos);
  EXPECT_TRUE(io::H5File::OpenRead(out).Exists("result/surrogates"));
  // The DEM run at the calibrated value reproduces the measurements within their std.
  EXPECT_LT(r.chi2, 9.0) << r.Summary(problem);

  // The material file carries the value, and a bed config that includes it reads it.
  const std::string material = problem.material_out;
  ASSERT_TRUE(std::filesystem::exists(material));
  std::ofstream(dir.File("run.yaml")) << "include: [scenario.yaml, " << material << "]\n";
  const Config run = Config::LoadFile(dir.File("run.yaml"));
  EXPECT_NEAR(run.Child("contact").List("pairs").Element(1).Require<double>("friction"), g,
              1e-5 * g);
  // `seedbed bed` takes it as it is.
  const scenario::BedReport bed = scenario::MakeBed(run, dir.File("material_bed.h5"), false);
  EXPECT_GT(bed.clumps, 0);

  // 3. Again on the finished file: every DEM run is reused, the answer is the same.
  CountingExecutor third;
  const CalibrationResult again = Calibrate(problem, out, third, resume);
  EXPECT_TRUE(again.complete);
  EXPECT_EQ(third.beds + third.passes, 0);
  EXPECT_EQ(again.dem_runs, r.dem_runs);
  EXPECT_DOUBLE_EQ(again.theta(0), g);
}

}  // namespace
}  // namespace seedbed::calibration
