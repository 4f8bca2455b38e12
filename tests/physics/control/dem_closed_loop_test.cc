// Closed loop on the DEM plant (experiments/plants/dem_plant.h): a tiny settled slice (about 180
// clods, 0.3 m long), a 100 mm roller and short tracks of a few tiles, so that each run takes a few
// seconds. The controller reacts in the right direction, the soil is recycled (tiles appended
// ahead, compacted soil dropped behind) so the track exceeds the bin, the same seed gives the
// same bits, and a stopped run resumes to the bit.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "experiments/control/experiment.h"
#include "experiments/plants/dem_plant.h"
#include "seedbed/core/config.h"
#include "seedbed/core/error.h"
#include "seedbed/scenario/bed.h"
#include "tests/fixtures/cached_fixture.h"
#include "tests/fixtures/run_seedbed.h"

namespace seedbed::experiments {
namespace {

// The bed: the scenario tests' tiny slice, 70 mm wide (the periodic width must exceed twice the
// largest clump).
constexpr const char* kBed = R"(# tests/physics/control/dem_closed_loop_test.cc
seed: 3
bed:
  length_m: 0.3
  width_m: 0.07
  depth_m: 0.05
  fill:
    batch_height_m: 0.06
    batch_time_s: 0.1
    scale: {distribution: uniform, min: 1.0, max: 1.5}
  settle: {max_time_s: 0.5, speed_mps: 0.02, check_interval_s: 0.02}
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
    - materials: [soil, steel]
      model: eepa
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
)";

std::string TinyDemBed() {
  static const testing::CachedFixture fixture("dem_plant_bed", kBed);
  fixture.Ensure("bed", [&](const std::filesystem::path& dir) {
    scenario::MakeBed(Config::FromString(kBed, {}, "dem_plant_bed"), (dir / "bed.h5").string(),
                      /*resume=*/false);
  });
  return fixture.File("bed.h5");
}

// A fast controller (10 ms samples, 50 ms statistical period, 100 mm/s rod) so that it acts
// within a track of a few tiles; the linkage puts the roller bottom at the bed surface at
// z = 285 mm, so initial_rod_mm is the initial height + 285.
std::string RunConfig(double setpoint_N, double initial_rod_mm, double track_m) {
  return StrCat(R"(
run:
  name: dem
  speed_mps: 1.5
  track_length_m: )",
                track_m, R"(
  lead_in_m: 0.15
  readings: 4
  setpoint_N: )",
                setpoint_N, R"(
  initial_rod_mm: )",
                initial_rod_mm, R"(
  seed: 7
controller:
  type: fuzzy
  sample_period_s: 0.01
  fuzzy:
    statistics: {period_s: 0.05}
actuator:
  rod_speed_mmps: 100
  linkage: {rod_ref_mm: 285, height_at_ref_mm: 0}
plant:
  type: dem
  dem:
    bed: )",
                TinyDemBed(), R"(
    roller: {diameter_m: 0.1, approach_m: 0.005}
    probes: {depth_m: 0.02, clearance_m: 0.005}
)");
}

struct DemRun {
  RunResult result;
  std::int64_t tiles = 0, dropped = 0;
  std::size_t max_clumps = 0, tile_clumps = 0;
  double tile_length = 0, rear = 0;
  std::vector<DemPlant::Probe> probes;
};

DemRun RunDem(const std::string& yaml) {
  Experiment ex = BuildExperiment(Config::FromString(yaml, {}, "dem_test.yaml"));
  auto* dem = dynamic_cast<DemPlant*>(ex.plant.get());
  if (dem == nullptr) throw InternalError("not a DEM plant");
  ElectricCylinder cylinder(ex.cylinder, ex.run.initial_rod_mm);
  DemRun out;
  out.result = RunClosedLoop(ex.run, *ex.controller, cylinder, *ex.plant);
  out.tiles = dem->TilesLaid();
  out.dropped = dem->ClumpsDropped();
  out.max_clumps = dem->MaxClumps();
  out.tile_length = dem->TileLength_m();
  out.rear = dem->SoilRear_m();
  out.probes = dem->probes();
  for (const auto& [key, value] : out.result.plant_info) {
    if (key == "tile_clumps") out.tile_clumps = std::stoul(value);
  }
  return out;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void ExpectSameRun(const RunResult& a, const RunResult& b) {
  EXPECT_TRUE(SameBits(a.series.force_N, b.series.force_N));
  EXPECT_TRUE(SameBits(a.series.rod_mm, b.series.rod_mm));
  EXPECT_TRUE(SameBits(a.series.roller_height_mm, b.series.roller_height_mm));
  EXPECT_TRUE(SameBits(a.series.depth_mm, b.series.depth_mm));
  EXPECT_TRUE(SameBits(a.series.drive_cmd_s, b.series.drive_cmd_s));
  EXPECT_TRUE(SameBits(a.reading_sc_kPa, b.reading_sc_kPa));
  EXPECT_EQ(a.series.label, b.series.label);
}

TEST(DemClosedLoop, ForceBelowSetPointDrivesTheRollerDeeper) {
  // Starts 5 mm above the surface with a set point far above what the first contact gives.
  const DemRun r = RunDem(RunConfig(1000, 290, 0.6));
  const TimeSeries& s = r.result.series;
  ASSERT_GT(s.Size(), 30u);
  EXPECT_EQ(s.force_N.front(), 0.0);  // not yet on the soil
  // While the force is below the set point the rod only goes down (deeper), never up.
  bool moved_down = false;
  for (std::size_t k = 1; k < s.Size() && s.force_N[k - 1] < 1000 - 300; ++k) {
    ASSERT_LE(s.rod_mm[k], s.rod_mm[k - 1]) << "t = " << s.time_s[k];
    moved_down |= s.rod_mm[k] < s.rod_mm[k - 1];
  }
  EXPECT_TRUE(moved_down);
  EXPECT_LT(s.roller_height_mm.back(), -5.0);  // from +5 mm to below the surface
  EXPECT_GT(s.depth_mm.back(), 0.0);
  // The force grows as the roller goes deeper.
  const std::size_t half = s.Size() / 2;
  double early = 0, late = 0;
  for (std::size_t k = 0; k < half; ++k) early += s.force_N[k];
  for (std::size_t k = half; k < s.Size(); ++k) late += s.force_N[k];
  EXPECT_GT(late / static_cast<double>(s.Size() - half), early / static_cast<double>(half));
}

TEST(DemClosedLoop, ForceAboveSetPointLiftsTheRoller) {
  // Starts 20 mm deep with a set point well below the force there.
  const DemRun r = RunDem(RunConfig(100, 265, 0.6));
  const TimeSeries& s = r.result.series;
  EXPECT_GT(*std::max_element(s.force_N.begin(), s.force_N.end()), 100 + 300);
  for (std::size_t k = 1; k < s.Size(); ++k) {
    ASSERT_GE(s.rod_mm[k], s.rod_mm[k - 1]) << "t = " << s.time_s[k];  // never deeper
  }
  EXPECT_GT(s.rod_mm.back(), s.rod_mm.front() + 3);
}

TEST(DemClosedLoop, SoilIsRecycledSoTheTrackExceedsTheBin) {
  const double track = 1.2;  // four tiles
  const DemRun r = RunDem(RunConfig(1000, 290, track));
  ASSERT_GT(r.tile_clumps, 0u);
  EXPECT_GT(track, 3.5 * r.tile_length);
  EXPECT_GE(r.tiles, 4);                                               // fresh soil appended ahead
  EXPECT_GT(r.dropped, static_cast<std::int64_t>(2 * r.tile_clumps));  // compacted soil dropped
  EXPECT_GT(r.rear, track - 4 * r.tile_length);  // the rear of the soil followed the roller
  // The world never held more than three tiles, although the track is four tiles long.
  EXPECT_LT(r.max_clumps, 3 * r.tile_clumps);
  // Probes at equal intervals along the measured part of the track, each with a reading.
  ASSERT_EQ(r.probes.size(), 4u);
  const double spacing = (track - 0.15) / 4;
  for (std::size_t j = 0; j < r.probes.size(); ++j) {
    EXPECT_NEAR(r.probes[j].x, 0.15 + (j + 0.5) * spacing, 1e-12);
    EXPECT_EQ(r.probes[j].state, 2);
    EXPECT_TRUE(std::isfinite(r.probes[j].sc_kPa));
    EXPECT_GT(r.probes[j].sc_kPa, 0.0);
    EXPECT_EQ(r.result.reading_sc_kPa[j], r.probes[j].sc_kPa);
  }
  // The same metrics as with the surrogate plant.
  EXPECT_TRUE(std::isfinite(r.result.metrics.sc_mean_kPa));
  EXPECT_GE(r.result.metrics.within_band_fraction, 0.0);
}

TEST(DemClosedLoop, SameSeedSameBits) {
  const std::string yaml = RunConfig(1000, 290, 0.6);
  const DemRun a = RunDem(yaml);
  const DemRun b = RunDem(yaml);
  ExpectSameRun(a.result, b.result);
  EXPECT_EQ(a.tiles, b.tiles);
  EXPECT_EQ(a.dropped, b.dropped);
}

TEST(DemClosedLoop, StoppedRunResumesToTheBit) {
  const std::string yaml = RunConfig(1000, 290, 0.75);
  // A fresh document for each process-like call (reading a config fills in its defaults).
  auto root = [&] { return Config::FromString(yaml, {}, "dem_test.yaml"); };
  const std::string path =
      (std::filesystem::temp_directory_path() / StrCat("dem_resume_", ::getpid(), ".h5")).string();
  CheckpointOptions stop;
  stop.path = path;
  stop.stop = [](std::size_t, std::size_t k) { return k == 23; };  // mid-track, tile 1
  const ExperimentsOutcome stopped = RunExperiments(root(), stop);
  ASSERT_FALSE(stopped.completed);
  ASSERT_TRUE(std::filesystem::exists(path));
  CheckpointOptions resume;
  resume.path = path;
  resume.resume = true;
  const ExperimentsOutcome resumed = RunExperiments(root(), resume);
  ASSERT_TRUE(resumed.completed);
  EXPECT_FALSE(std::filesystem::exists(path));  // removed once the run finished
  const ExperimentsOutcome fresh = RunExperiments(root(), {});
  ASSERT_TRUE(fresh.completed);
  ASSERT_EQ(resumed.runs.size(), 1u);
  ExpectSameRun(fresh.runs[0].result, resumed.runs[0].result);
}

TEST(DemClosedLoop, BadPlantConfigsAreNamed) {
  auto error_of = [](const std::string& yaml) {
    try {
      RunDem(yaml);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string base = RunConfig(1000, 290, 0.6);
  std::string floor = base;
  floor.replace(floor.find("depth_m: 0.02"), 13, "depth_m: 0.05");
  EXPECT_NE(error_of(floor).find("reaches the floor"), std::string::npos) << error_of(floor);
  std::string missing = base;
  missing.replace(missing.find("bed: "), 5, "bedd: ");
  EXPECT_NE(error_of(missing).find("plant.dem.bed: missing"), std::string::npos)
      << error_of(missing);
  const std::string too_deep = error_of(RunConfig(1000, 240, 0.6));  // 45 mm below a 47 mm bed
  EXPECT_NE(too_deep.find("above the floor"), std::string::npos) << too_deep;
}

TEST(DemClosedLoop, CtrlCWritesACheckpointAndResumeFinishesTheRun) {
  // `seedbed control` as a user runs it: SIGINT mid-run, then --resume (the bits of a resumed run
  // are checked above; here the command line: exit status, files, the finished output).
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / StrCat("dem_ctrl_c_", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  testing::WriteText(dir / "run.yaml", RunConfig(1000, 290, 2.0));
  const std::string out = (dir / "run.h5").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (dir / "stopped.txt").string();
    ::freopen(log.c_str(), "w", stdout);
    ::freopen(log.c_str(), "a", stderr);
    const std::string bin = testing::SeedbedBinary(), config = (dir / "run.yaml").string();
    // A checkpoint every 50 ms of run time: its first file shows the run is in its loop (and
    // its Ctrl-C handler installed), however slow the machine.
    ::execl(bin.c_str(), bin.c_str(), "control", config.c_str(), "--out", out.c_str(),
            "--checkpoint-interval", "0.05", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path checkpoint = dir / "run.checkpoint.h5";
  for (int k = 0; k < 1200 && !fs::exists(checkpoint); ++k) ::usleep(50 * 1000);
  ASSERT_TRUE(fs::exists(checkpoint)) << "no checkpoint within 60 s";
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string stopped = testing::ReadText(dir / "stopped.txt");
  ASSERT_TRUE(WIFEXITED(status)) << stopped;
  EXPECT_EQ(WEXITSTATUS(status), 0) << stopped;
  EXPECT_NE(stopped.find("continue with --resume"), std::string::npos) << stopped;
  EXPECT_TRUE(fs::exists(dir / "run.checkpoint.h5"));
  EXPECT_FALSE(fs::exists(out));
  const testing::CommandResult r =
      testing::RunSeedbed({"control", (dir / "run.yaml").string(), "--out", out, "--resume"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("resum"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "run.checkpoint.h5"));
  fs::remove_all(dir);
}

TEST(DemClosedLoop, ExampleConfigIsValid) {
  // Every key of the shipped DEM example is known (the bed itself is read only when it runs).
  const Experiment ex = BuildExperiment(Config::LoadFile(
      std::string(SEEDBED_SOURCE_DIR) + "/experiments/configs/dem_quickstart.yaml"));
  EXPECT_EQ(ex.plant->Name(), "dem");
  EXPECT_EQ(ex.controller->Name(), "fuzzy");
  EXPECT_DOUBLE_EQ(ex.controller->SamplePeriod_s(), 0.01);
}

}  // namespace
}  // namespace seedbed::experiments
