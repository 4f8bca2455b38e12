// `seedbed sweep` on the tiny scenario (tests/fixtures/tiny_compaction.h): the merged file holds
// exactly the documented datasets, the CSV and the HDF5 file give `seedbed fit` the same sweep,
// a stopped sweep resumes without rerunning finished points, a failing point is recorded and the
// sweep goes on, worker processes give the same bits as a run in this process, and bad input
// stops before any simulation.
#include "seedbed/scenario/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "calibration/fit/sweep.h"
#include "seedbed/core/error.h"
#include "seedbed/core/version.h"
#include "seedbed/io/h5.h"
#include "tests/fixtures/expect_error.h"
#include "tests/fixtures/tiny_compaction.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::scenario {
namespace {

namespace fs = std::filesystem;
using io::testing::TempDir;
using seedbed::testing::kTinyCompaction;
using seedbed::testing::kTinySweepGrid;
using seedbed::testing::TinyBed;
using seedbed::testing::TinySweep;

// The merged sweep file as docs/scenario.md documents it.
const std::vector<std::string> kResults = {"speed_mps",
                                           "depth_mm",
                                           "Fn0_N",
                                           "Fn0_std_N",
                                           "SC_kPa",
                                           "SC_std_kPa",
                                           "Fn_std_N",
                                           "Fn0_samples",
                                           "Fn0_effective_samples",
                                           "SC_probe_std_kPa",
                                           "SC_mean_kPa",
                                           "probes",
                                           "draught_N",
                                           "t1_s",
                                           "t2_s",
                                           "Fn_slope_N_per_m",
                                           "Fn_rise",
                                           "Fn_rise_se",
                                           "wall_s",
                                           "steps",
                                           "spheres",
                                           "sphere_steps_per_s",
                                           "point"};
const std::vector<std::string> kPoints = {"speed_mps", "depth_mm", "Fn0_N", "SC_kPa", "status",
                                          "message",   "file",     "rank",  "ran"};
const std::vector<std::string> kInput = {"config", "seed", "seedbed_version", "bed"};
const std::vector<std::string> kBedAttributes = {
    "file",           "surface_height_m", "clumps", "spheres", "bulk_density_kg_m3",
    "solid_fraction", "description"};
const std::vector<std::string> kSummary = {
    "points",   "done",         "failed",      "pending",
    "complete", "ranks",        "jobs",        "threads_per_point",
    "wall_s",   "total_wall_s", "invocations", "line"};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

Config TinyConfig(const std::string& grid = kTinySweepGrid, const std::string& extra = "",
                  const std::vector<std::string>& overrides = {}) {
  return Config::FromString(std::string(kTinyCompaction) + grid + extra, overrides,
                            "tiny_sweep.yaml");
}

// A copy of the shared sweep's points in `dir`, as if an earlier run had written them there.
SweepOptions CopyOfSharedSweep(const TempDir& dir) {
  const SweepResult shared = TinySweep();
  fs::copy(shared.paths.points_dir, dir.File("sweep_points"), fs::copy_options::recursive);
  SweepOptions o;
  o.out = dir.File("sweep.h5");
  o.bed = TinyBed();
  o.resume = true;
  return o;
}

TEST(Sweep, MergedFileHoldsExactlyTheDocumentedDatasets) {
  const SweepResult r = TinySweep();
  EXPECT_EQ(Sorted(SweepResultColumns()), Sorted(kResults));
  io::H5File f = io::H5File::OpenRead(r.paths.out);
  EXPECT_EQ(f.Attribute<std::string>("kind"), "sweep");
  EXPECT_EQ(f.Attribute<std::string>("seedbed_version"), kVersion);
  EXPECT_EQ(Sorted(f.Children()), Sorted({"input", "results", "points", "summary"}));
  EXPECT_EQ(f.OpenGroup("results").Children(), Sorted(kResults));
  EXPECT_EQ(f.OpenGroup("points").Children(), Sorted(kPoints));
  EXPECT_EQ(f.OpenGroup("input").Children(), Sorted(kInput));
  EXPECT_EQ(Sorted(f.OpenGroup("input/bed").AttributeNames()), Sorted(kBedAttributes));
  EXPECT_EQ(Sorted(f.OpenGroup("summary").AttributeNames()), Sorted(kSummary));
  const std::string config = f.ReadString("input/config");
  EXPECT_NE(config.find("depths_mm"), std::string::npos);
  EXPECT_NE(config.find("checkpoint_interval_s"), std::string::npos);  // resolved defaults
  EXPECT_EQ(f.ReadScalar<std::int64_t>("input/seed"), 3);
  EXPECT_EQ(f.OpenGroup("summary").Attribute<std::int64_t>("complete"), 1);
  EXPECT_EQ(
      f.OpenGroup("results").ReadStrings("point"),
      (std::vector<std::string>{"sweep_points/h10mm_v1.5mps.h5", "sweep_points/h20mm_v1.5mps.h5",
                                "sweep_points/h30mm_v1.5mps.h5"}));
  const std::string doc = ReadFile(SEEDBED_SOURCE_DIR "/docs/scenario.md");
  for (const auto* list : {&kResults, &kPoints, &kInput, &kBedAttributes, &kSummary}) {
    for (const auto& name : *list) {
      EXPECT_NE(doc.find("`" + name + "`"), std::string::npos) << name << " undocumented";
    }
  }
}

// The CSV has exactly the five columns of issue 4; the HDF5 file gives the fit the same values
// and, in addition, the Fn0 standard errors.
TEST(Sweep, CsvAndHdf5GiveTheFitTheSameSweep) {
  const SweepResult r = TinySweep();
  const calibration::Sweep h5 = calibration::ReadSweepH5(r.paths.out);
  const calibration::Sweep csv = calibration::ReadSweepCsv(r.paths.csv);
  ASSERT_EQ(h5.Size(), 3u);
  EXPECT_EQ(h5.speed_mps, csv.speed_mps);
  EXPECT_EQ(h5.depth_mm, csv.depth_mm);
  EXPECT_EQ(h5.fn0_N, csv.fn0_N);
  EXPECT_EQ(h5.sc_kPa, csv.sc_kPa);
  EXPECT_EQ(h5.sc_std_kPa, csv.sc_std_kPa);
  ASSERT_EQ(h5.sc_std_kPa.size(), 3u);
  ASSERT_EQ(h5.fn0_std_N.size(), 3u);
  EXPECT_TRUE(csv.fn0_std_N.empty());
  const std::string text = ReadFile(r.paths.csv);
  std::istringstream lines(text);
  std::string line, header;
  while (std::getline(lines, line)) {
    if (!line.empty() && line[0] != '#') {
      header = line;
      break;
    }
  }
  EXPECT_EQ(header, "speed_mps,depth_mm,Fn0_N,SC_kPa,SC_std_kPa") << text;
  for (std::size_t i = 0; i < 3; ++i) {
    // The fit's sigma is the uncertainty of the value: the standard errors.
    EXPECT_EQ(h5.sc_std_kPa[i], r.points[i].row.SC_std_kPa);
    EXPECT_LT(h5.sc_std_kPa[i], r.points[i].row.SC_probe_std_kPa);
    EXPECT_EQ(h5.fn0_std_N[i], r.points[i].row.Fn0_std_N);
    EXPECT_LT(h5.fn0_std_N[i], r.points[i].row.Fn_std_N);
  }
}

TEST(Sweep, ResumeSkipsFinishedPointsAndRecordsAFailingPoint) {
  TempDir dir;
  SweepOptions o = CopyOfSharedSweep(dir);
  // Nothing left to run: every point is found finished, with the same results.
  const SweepResult again = RunSweep(TinyConfig(), o);
  ASSERT_EQ(again.Count(PointStatus::kDone), 3);
  EXPECT_EQ(again.invocations, 1);  // the first to write this merged file
  EXPECT_EQ(again.total_wall_s, again.wall_s);
  for (const auto& p : again.points) EXPECT_FALSE(p.ran) << p.name;
  const SweepResult shared = TinySweep();
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(again.points[i].row.Fn0_N, shared.points[i].row.Fn0_N);

  // The grid grows by one point whose checkpoint (from a crash, say) is unreadable: that point
  // fails with the message, the others are still not rerun, the results keep them.
  const std::string grid = "sweep: {depths_mm: [10, 20, 30, 25], speeds_mps: [1.5]}\n";
  std::ofstream(dir.File("sweep_points/h25mm_v1.5mps.checkpoint.h5")) << "garbage";
  const SweepResult grown = RunSweep(TinyConfig(grid), o);
  ASSERT_EQ(grown.points.size(), 4u);
  EXPECT_EQ(grown.Count(PointStatus::kDone), 3);
  ASSERT_EQ(grown.Count(PointStatus::kFailed), 1);
  const SweepPoint& bad = grown.points[2];  // ascending depth: 10, 20, 25, 30
  EXPECT_EQ(bad.depth_mm, 25);
  EXPECT_EQ(bad.status, PointStatus::kFailed);
  EXPECT_TRUE(bad.ran);
  EXPECT_NE(bad.message.find("h25mm_v1.5mps.checkpoint.h5"), std::string::npos) << bad.message;
  EXPECT_TRUE(fs::exists(dir.File("sweep_points/h25mm_v1.5mps.failed.json")));
  for (const auto& p : grown.points) {
    if (p.status == PointStatus::kDone) {
      EXPECT_FALSE(p.ran) << p.name;
    }
  }
  io::H5File f = io::H5File::OpenRead(o.out);
  EXPECT_EQ(f.OpenGroup("points").ReadStrings("status"),
            (std::vector<std::string>{"done", "done", "failed", "done"}));
  EXPECT_EQ(f.OpenGroup("points").ReadStrings("message")[2], bad.message);
  EXPECT_EQ(f.OpenGroup("results").ReadVector<double>("depth_mm"),
            (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(f.OpenGroup("summary").Attribute<std::int64_t>("complete"), 1);
  // The wall time of the sweep adds up over its invocations.
  EXPECT_EQ(grown.invocations, 2);
  EXPECT_EQ(grown.total_wall_s, again.wall_s + grown.wall_s);
  EXPECT_EQ(f.OpenGroup("summary").Attribute<std::int64_t>("invocations"), 2);
  EXPECT_EQ(f.OpenGroup("summary").Attribute<double>("total_wall_s"), grown.total_wall_s);
  EXPECT_NE(grown.Describe().find("over 2 invocations"), std::string::npos) << grown.Describe();
  f.Close();
  EXPECT_EQ(calibration::ReadSweepCsv(dir.File("sweep.csv")).Size(), 3u);

  // Resumed again, the failed point is skipped with its message (unless --retry-failed).
  const SweepResult skipped = RunSweep(TinyConfig(grid), o);
  EXPECT_EQ(skipped.points[2].status, PointStatus::kFailed);
  EXPECT_FALSE(skipped.points[2].ran);
  EXPECT_EQ(skipped.points[2].message, bad.message);
}

TEST(Sweep, AnEarlierSweepIsNeverOverwritten) {
  TempDir dir;
  SweepOptions o = CopyOfSharedSweep(dir);
  o.resume = false;
  EXPECT_ERROR(RunSweep(TinyConfig(), o),
               "holds the points of an earlier sweep; continue it with "
               "--resume");
  o.resume = true;
  EXPECT_ERROR(RunSweep(TinyConfig(kTinySweepGrid, "window: {band_fraction: 0.1}\n"), o),
               "was started with another config (only the `sweep` grid may change on --resume)");
  // Another bed (same config, other bytes) for the same points.
  const std::string other = dir.File("other_bed.h5");
  fs::copy_file(TinyBed(), other);
  {
    io::H5File f = io::H5File::OpenReadWrite(other);
    f.SetAttribute("note", "touched");
  }
  o.bed = other;
  EXPECT_ERROR(RunSweep(TinyConfig(), o), "the sweep was started from another bed");
  EXPECT_EQ(calibration::ReadSweepH5(TinySweep().paths.out).Size(), 3u);
}

TEST(Sweep, BadInputStopsBeforeAnySimulation) {
  TempDir dir;
  SweepOptions o;
  o.out = dir.File("sweep.h5");
  o.bed = TinyBed();
  EXPECT_ERROR(RunSweep(TinyConfig("sweep: {depths_mm: [10, 60], speeds_mps: [1]}\n"), o),
               "sweep.depths_mm: 60 mm is deeper than the bed (bed.depth_m = 0.05 m)");
  EXPECT_ERROR(RunSweep(TinyConfig("sweep: {depths_mm: [10, 49], speeds_mps: [1]}\n"), o),
               "sweep.depths_mm: 49 mm is deeper than the bed " + TinyBed());
  EXPECT_ERROR(RunSweep(TinyConfig(kTinySweepGrid, "", {"probes.count=1"}), o),
               "probes.count = 1: a sweep needs at least 2 probes per pass");
  EXPECT_ERROR(RunSweep(TinyConfig("sweep: {depths_mm: [10], speeds_mps: [-1]}\n"), o),
               "sweep.speeds_mps: -1: must be > 0");
  EXPECT_ERROR(RunSweep(TinyConfig(kTinySweepGrid, "sweep_typo: 1\n"), o), "sweep_typo");
  o.jobs = 0;
  EXPECT_ERROR(RunSweep(TinyConfig(), o), "--jobs = 0: must be >= 1");
  o.jobs = 1;
  o.bed = dir.File("missing.h5");
  EXPECT_ERROR(RunSweep(TinyConfig(), o), "--bed " + dir.File("missing.h5") + ": no such file");
  o.bed = TinyBed();
  o.out = dir.File("sweep");
  EXPECT_ERROR(RunSweep(TinyConfig(), o), "must end in .h5");
  EXPECT_FALSE(fs::exists(dir.File("sweep_points/h10mm_v1mps.h5")));
  EXPECT_FALSE(fs::exists(dir.File("sweep.h5")));
}

TEST(Sweep, WorkerProcessesGiveTheSameBitsAsThisProcess) {
  const std::string seedbed = SEEDBED_BINARY_DIR "/bin/seedbed";
  ASSERT_EQ(access(seedbed.c_str(), X_OK), 0) << seedbed << " is not built";
  TempDir dir;
  SweepOptions o;
  o.out = dir.File("sweep.h5");
  o.bed = TinyBed();
  o.jobs = 2;  // two `seedbed compact` workers of one thread each on a 2-core machine
  o.worker_program = seedbed;
  const SweepResult workers =
      RunSweep(TinyConfig("sweep: {depths_mm: [10, 30], speeds_mps: [1.5]}\n"), o);
  ASSERT_EQ(workers.Count(PointStatus::kDone), 2) << workers.points[0].message;
  EXPECT_EQ(workers.jobs, 2);
  const SweepResult shared = TinySweep();
  for (const SweepPoint& p : workers.points) {
    EXPECT_TRUE(p.ran);
    EXPECT_TRUE(fs::exists(dir.File("sweep_points/" + p.name + ".log")));
    const SweepPoint& q = shared.points[p.depth_mm == 10 ? 0 : 2];
    ASSERT_EQ(q.name, p.name);
    EXPECT_EQ(p.row.Fn0_N, q.row.Fn0_N) << p.name;
    EXPECT_EQ(p.row.SC_kPa, q.row.SC_kPa) << p.name;
    EXPECT_EQ(p.row.Fn0_std_N, q.row.Fn0_std_N) << p.name;
    EXPECT_EQ(p.row.steps, q.row.steps) << p.name;
  }
}

}  // namespace
}  // namespace seedbed::scenario
