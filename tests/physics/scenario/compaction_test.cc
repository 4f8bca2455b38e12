// The compaction scenario on a tiny bed (tests/fixtures/tiny_compaction.h): Fn0 grows with depth,
// a probe's force grows with penetration, SC is positive and finite, the output files hold every
// documented dataset (and nothing undocumented), and bad input stops before any simulation.
#include "seedbed/scenario/compaction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "seedbed/core/error.h"
#include "seedbed/io/h5.h"
#include "tests/fixtures/tiny_compaction.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::scenario {
namespace {

namespace fs = std::filesystem;
using io::testing::TempDir;
using seedbed::testing::kTinyCompaction;
using seedbed::testing::TinyBed;
using seedbed::testing::TinyFixture;
using seedbed::testing::TinySweep;

// The /compaction group of a pass file as docs/scenario.md documents it: attributes, then
// datasets. A dataset or attribute added to WriteCompactionResult must be added here and there.
const std::vector<std::string> kCompactionAttributes = {"speed_mps",
                                                        "depth_mm",
                                                        "surface_height_m",
                                                        "slice_width_m",
                                                        "force_scale",
                                                        "Fn0_N",
                                                        "Fn0_std_N",
                                                        "draught_N",
                                                        "Fn_slope_N_per_m",
                                                        "Fn_rise",
                                                        "Fn_rise_se",
                                                        "t0_s",
                                                        "t1_s",
                                                        "t2_s",
                                                        "t3_s",
                                                        "SC_kPa",
                                                        "SC_mean_kPa",
                                                        "SC_std_kPa",
                                                        "probe_dt_s",
                                                        "free_fraction_pass",
                                                        "free_fraction_probes",
                                                        "clumps",
                                                        "spheres",
                                                        "steps",
                                                        "wall_s",
                                                        "sphere_steps_per_s",
                                                        "description"};
const std::vector<std::string> kCompactionDatasets = {
    "roller/time",  "roller/Fn",    "roller/draught", "roller/x",
    "probes/x",     "probes/y",     "probes/surface", "probes/time",
    "probes/depth", "probes/force", "probes/Fp_mean", "probes/SC"};
// Top-level groups of a pass file (run context, snapshots, sensors) and what they hold.
const std::vector<std::string> kPassGroups = {"input",   "particles",  "sensors",
                                              "summary", "compaction", "h5md"};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every dataset below `g`, as paths relative to it.
void Datasets(const io::Group& g, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& name : g.Children()) {
    const std::string path = prefix.empty() ? name : prefix + "/" + name;
    if (g.IsGroup(name)) {
      Datasets(g.OpenGroup(name), path, out);
    } else {
      out.insert(path);
    }
  }
}

const SweepPoint& Point(const SweepResult& r, double depth) {
  for (const auto& p : r.points) {
    if (p.depth_mm == depth) return p;
  }
  throw Error(StrCat("no point at ", depth, " mm"));
}

TEST(CompactionScenario, Fn0IncreasesWithDepth) {
  const SweepResult r = TinySweep();
  ASSERT_EQ(r.Count(PointStatus::kDone), 3) << r.Describe();
  const SweepRow& h10 = Point(r, 10).row;
  const SweepRow& h20 = Point(r, 20).row;
  const SweepRow& h30 = Point(r, 30).row;
  std::printf("Fn0: %.1f +- %.1f N (10 mm), %.1f +- %.1f N (20 mm), %.1f +- %.1f N (30 mm)\n",
              h10.Fn0_N, h10.Fn0_std_N, h20.Fn0_N, h20.Fn0_std_N, h30.Fn0_N, h30.Fn0_std_N);
  EXPECT_GT(h10.Fn0_N, 0);
  // Each step is larger than the combined fluctuation of Fn over the two windows (Fn0_std_N is
  // the std of the 1 kHz samples of Fn in the window, not the standard error of their mean,
  // which is several times smaller): the steps stand out of the clod-by-clod force fluctuation.
  EXPECT_GT(h20.Fn0_N - h10.Fn0_N, std::hypot(h10.Fn0_std_N, h20.Fn0_std_N));
  EXPECT_GT(h30.Fn0_N - h20.Fn0_N, std::hypot(h20.Fn0_std_N, h30.Fn0_std_N));
  // The window is inside the pass and Fn0 is the mean of Fn there.
  for (const SweepPoint& p : r.points) {
    io::H5File f = io::H5File::OpenRead(r.paths.PassFile(p.name));
    const CompactionResult c = ReadCompactionResult(f.OpenGroup("compaction"));
    EXPECT_LT(c.window.t0, c.window.t1);
    EXPECT_LT(c.window.t1, c.window.t2);
    EXPECT_LT(c.window.t2, c.window.t3);
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < c.time_s.size(); ++k) {
      if (c.time_s[k] >= c.window.t1 && c.time_s[k] <= c.window.t2) sum += c.Fn_N[k], ++n;
    }
    EXPECT_NEAR(c.Fn0_N, sum / n, 1e-9 * std::abs(c.Fn0_N));
  }
}

TEST(CompactionScenario, ProbeForceRisesWithPenetration) {
  const SweepResult r = TinySweep();
  const SweepPoint& p = Point(r, 20);
  io::H5File f = io::H5File::OpenRead(r.paths.PassFile(p.name));
  const CompactionResult c = ReadCompactionResult(f.OpenGroup("compaction"));
  const auto& depth = c.probe_depth_m;
  ASSERT_GT(depth.size(), 8u);
  // The tips start `clearance` above the surface and end `depth` below it, at constant speed.
  EXPECT_NEAR(depth.front(), -0.005, 0.002);
  EXPECT_NEAR(depth.back(), 0.02, 0.002);
  EXPECT_TRUE(std::is_sorted(depth.begin(), depth.end()));
  // Mean force in air is about zero; over the last quarter (15-20 mm) it is several times that
  // of the first quarter below the surface (0-5 mm), for the average and for most probes. A
  // single probe on a bed this small can push one clod ahead of it and lose it (its force then
  // falls), so "most" is more than half of the eight.
  auto mean_between = [&](const std::vector<double>& force, double lo, double hi) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < depth.size(); ++k) {
      if (depth[k] >= lo && depth[k] < hi) sum += force[k], ++n;
    }
    return sum / std::max(n, 1);
  };
  const double air = mean_between(c.Fp_mean_N, -0.01, -0.002);
  const double shallow = mean_between(c.Fp_mean_N, 0.0, 0.005);
  const double deep = mean_between(c.Fp_mean_N, 0.015, 0.021);
  std::printf("Fp mean: %.3f N in air, %.3f N at 0-5 mm, %.3f N at 15-20 mm\n", air, shallow, deep);
  EXPECT_LT(std::abs(air), 0.05 * deep);
  EXPECT_GT(deep, 2 * shallow);
  int rising = 0;
  for (const auto& force : c.probe_force_N) {
    if (mean_between(force, 0.015, 0.021) > mean_between(force, 0.0, 0.005)) ++rising;
  }
  std::printf("%d of %zu probes rising\n", rising, c.probe_force_N.size());
  ASSERT_EQ(c.probe_force_N.size(), 8u);
  EXPECT_GT(rising, 4);
  // Fp,max of the average is in the deeper half of the 20 mm below the surface.
  const auto peak = std::max_element(c.Fp_mean_N.begin(), c.Fp_mean_N.end());
  EXPECT_GT(depth[peak - c.Fp_mean_N.begin()], 0.01);
}

TEST(CompactionScenario, CompactnessIsPositiveAndFinite) {
  const SweepResult r = TinySweep();
  for (const SweepPoint& p : r.points) {
    ASSERT_EQ(p.status, PointStatus::kDone) << p.name << ": " << p.message;
    const SweepRow& row = p.row;
    std::printf("%s: SC = %.1f kPa (probes %.1f +- %.1f kPa, se %.2f), Fn0 = %.1f N\n",
                p.name.c_str(), row.SC_kPa, row.SC_mean_kPa, row.SC_probe_std_kPa, row.SC_std_kPa,
                row.Fn0_N);
    EXPECT_TRUE(std::isfinite(row.SC_kPa));
    EXPECT_GT(row.SC_kPa, 0);
    EXPECT_GT(row.SC_std_kPa, 0);
    // The standard error of the mean of 8 probes.
    EXPECT_NEAR(row.SC_std_kPa, row.SC_probe_std_kPa / std::sqrt(8.0),
                1e-12 * row.SC_probe_std_kPa);
    // SC (peak of the mean force) is at most the mean of the probes' own peaks.
    EXPECT_LE(row.SC_kPa, row.SC_mean_kPa * (1 + 1e-12));
    EXPECT_EQ(row.probes, 8);
  }
}

TEST(CompactionScenario, PassFileHoldsExactlyTheDocumentedDatasets) {
  const SweepResult r = TinySweep();
  io::H5File f = io::H5File::OpenRead(r.paths.PassFile(r.points.front().name));
  for (const auto& g : kPassGroups) EXPECT_TRUE(f.IsGroup(g)) << g;
  const io::Group c = f.OpenGroup("compaction");
  std::vector<std::string> attributes = c.AttributeNames();
  std::sort(attributes.begin(), attributes.end());
  std::vector<std::string> documented = kCompactionAttributes;
  std::sort(documented.begin(), documented.end());
  EXPECT_EQ(attributes, documented);
  std::set<std::string> datasets;
  Datasets(c, "", datasets);
  EXPECT_EQ(datasets,
            std::set<std::string>(kCompactionDatasets.begin(), kCompactionDatasets.end()));
  // ... and each has its row in docs/scenario.md.
  const std::string doc = ReadFile(SEEDBED_SOURCE_DIR "/docs/scenario.md");
  for (const auto& name : kCompactionAttributes) {
    EXPECT_NE(doc.find("`" + name + "`"), std::string::npos) << name << " undocumented";
  }
  for (const auto& name : kCompactionDatasets) {
    EXPECT_NE(doc.find("`" + name + "`"), std::string::npos) << name << " undocumented";
  }
}

// The snapshots of a pass start from the bed as the pass starts from it (step 0, every clump of
// the bed), follow output.snapshot_interval_s (0.1 s in the tiny config) and end with the final
// state; the sidecar lists every frame.
TEST(CompactionScenario, SnapshotsStartFromTheBedAndFollowTheInterval) {
  const SweepResult r = TinySweep();
  const std::string pass = r.paths.PassFile(r.points.front().name);
  io::H5File f = io::H5File::OpenRead(pass);
  const auto steps = f.ReadVector<std::int64_t>("particles/spheres/position/step");
  const auto times = f.ReadVector<double>("particles/spheres/position/time");
  ASSERT_GE(times.size(), 3u);
  EXPECT_EQ(steps.front(), 0);
  EXPECT_EQ(times.front(), 0.0);
  const double dt = f.OpenGroup("input").Attribute<double>("dt_s");
  for (std::size_t k = 1; k + 1 < times.size(); ++k) {
    EXPECT_NEAR(times[k] - times[k - 1], 0.1, 1.01 * dt) << "frame " << k;
  }
  EXPECT_GT(times.back(), times[times.size() - 2]);
  EXPECT_LE(times.back() - times[times.size() - 2], 0.1 + 1.01 * dt);
  // The first frame is the bed: every clump where the bed left it.
  const io::H5File bed = io::H5File::OpenRead(TinyBed());
  const auto bed_position = bed.ReadArray<double>("clumps/position").data;
  const auto frames = f.ReadArray<double>("particles/clumps/position/value");
  ASSERT_EQ(frames.shape.size(), 3u);
  ASSERT_EQ(frames.shape[1] * 3, bed_position.size());
  EXPECT_TRUE(std::equal(bed_position.begin(), bed_position.end(), frames.data.begin()));
  const std::string xdmf = ReadFile(pass.substr(0, pass.size() - 3) + ".xdmf");
  std::size_t listed = 0;
  for (auto at = xdmf.find("<Time "); at != std::string::npos; at = xdmf.find("<Time ", at + 1)) {
    ++listed;
  }
  EXPECT_EQ(listed, times.size());
}

// /input records the time step the pass ran with (the bed is read after the file is opened, so
// the time step is written again once it is known), not the placeholder of a scene without
// particles.
TEST(CompactionScenario, InputRecordsThePassTimeStep) {
  const SweepResult r = TinySweep();
  io::H5File f = io::H5File::OpenRead(r.paths.PassFile(r.points.front().name));
  const io::Group input = f.OpenGroup("input");
  const double dt = input.Attribute<double>("dt_s");
  // The default probe phase keeps the pass's time step.
  EXPECT_EQ(dt, f.OpenGroup("compaction").Attribute<double>("probe_dt_s"));
  const std::string report = input.Attribute<std::string>("time_step");
  EXPECT_EQ(report.find("nan"), std::string::npos) << report;
  EXPECT_NE(report.find(StrCat("dt = ", dt, " s")), std::string::npos) << report;
  EXPECT_NE(report.find("steps per contact"), std::string::npos) << report;
}

// The active zone (scenario/active_zone.h) moves only the soil near the roller and then near the
// probes. Held soil is rigid: with the zone ending 50 mm ahead of the tiny roller's front the
// soil it pushes jams against it and Fn0 more than doubles; 250 mm ahead Fn0 is that of the
// same pass without the zone (the sweep's 20 mm point) within 10 %, with part of the bed held.
TEST(CompactionScenario, ActiveZoneMovesOnlyTheSoilNearTheTools) {
  const SweepResult r = TinySweep();
  const SweepRow& full = Point(r, 20).row;
  TempDir dir;
  auto run = [&](double ahead, const std::string& name) {
    const std::string config =
        StrCat(kTinyCompaction, "active_zone: {roller_behind_m: 0.1, roller_ahead_m: ", ahead,
               ", probe_reach_m: 0.05}\n");
    const CompactionResult z = RunCompaction(Config::FromString(config, {}, "tiny.yaml"), TinyBed(),
                                             1.5, 20, dir.File(name), false);
    std::printf(
        "active zone %.0f mm ahead: %.1f %% free in the pass, %.1f %% in the probe "
        "phase; Fn0 %.1f N (without: %.1f N), SC %.1f kPa (without: %.1f kPa)\n",
        ahead * 1e3, 100 * z.free_fraction_pass, 100 * z.free_fraction_probes, z.Fn0_N, full.Fn0_N,
        z.SC_kPa, full.SC_kPa);
    EXPECT_GT(z.SC_kPa, 0);
    EXPECT_TRUE(std::isfinite(z.SC_kPa));
    return z;
  };
  const CompactionResult near = run(0.1, "near.h5");
  const CompactionResult far = run(0.3, "far.h5");
  EXPECT_GT(near.Fn0_N, 1.5 * full.Fn0_N);
  EXPECT_NEAR(far.Fn0_N, full.Fn0_N, 0.1 * full.Fn0_N);
  EXPECT_GT(near.free_fraction_pass, 0.3);
  EXPECT_LT(near.free_fraction_pass, 0.7);
  EXPECT_GT(far.free_fraction_pass, near.free_fraction_pass);
  EXPECT_LT(far.free_fraction_pass, 0.95);
  EXPECT_GT(far.free_fraction_probes, 0.1);
  EXPECT_LT(far.free_fraction_probes, 0.9);
  const CompactionResult back =
      ReadCompactionResult(io::H5File::OpenRead(dir.File("far.h5")).OpenGroup("compaction"));
  EXPECT_EQ(back.free_fraction_pass, far.free_fraction_pass);
  EXPECT_EQ(back.free_fraction_probes, far.free_fraction_probes);
  // Without the zone every clump is free.
  io::H5File f = io::H5File::OpenRead(r.paths.PassFile(Point(r, 20).name));
  EXPECT_EQ(f.OpenGroup("compaction").Attribute<double>("free_fraction_pass"), 1.0);
}

// Bad input stops with a clear message before any simulation: no output file is created and
// the call returns at once.
class CompactionErrors : public ::testing::Test {
 protected:
  void ExpectStops(const std::string& bed, double speed, double depth, const std::string& text,
                   const std::string& config = kTinyCompaction) {
    const std::string out = dir_.File("pass.h5");
    const auto t0 = std::chrono::steady_clock::now();
    try {
      RunCompaction(Config::FromString(config, {}, "tiny.yaml"), bed, speed, depth, out, false);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
    EXPECT_FALSE(fs::exists(out)) << "the run started";
  }
  TempDir dir_;
};

TEST_F(CompactionErrors, DepthDeeperThanTheBed) {
  ExpectStops(TinyBed(), 1.0, 60, "--depth = 60 mm is deeper than the bed (its surface is ");
}

TEST_F(CompactionErrors, SpeedNotPositive) {
  ExpectStops(TinyBed(), 0.0, 20, "--speed = 0 m/s: must be > 0");
  ExpectStops(TinyBed(), -1.0, 20, "--speed = -1 m/s: must be > 0");
  ExpectStops(TinyBed(), 1.0, -5, "--depth = -5 mm: must be >= 0");
}

TEST_F(CompactionErrors, BedFromAnotherConfig) {
  std::string other = kTinyCompaction;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  ExpectStops(TinyBed(), 1.0, 20,
              "was made with another config: seed = 3 there, 4 in tiny.yaml (make a new bed",
              other);
  std::string wider = kTinyCompaction;
  wider.replace(wider.find("width_m: 0.07"), 13, "width_m: 0.08");
  ExpectStops(TinyBed(), 1.0, 20, "bed.width_m = 0.07 there, 0.08 in tiny.yaml", wider);
}

TEST_F(CompactionErrors, ActiveZoneTooSmallForTheTools) {
  // The tiny roller's radius is 0.05 m: the zone must reach 0.1 m either side of its axis.
  ExpectStops(TinyBed(), 1.0, 20,
              "active_zone: roller_ahead_m = 0.08 m and roller_behind_m = 0.5 m must both be at "
              "least the roller radius + 0.05 m (0.1 m)",
              std::string(kTinyCompaction) + "active_zone: {roller_ahead_m: 0.08}\n");
  ExpectStops(TinyBed(), 1.0, 20,
              "active_zone: probe_reach_m = 0.01 m must be at least the probe radius + 0.02 m",
              std::string(kTinyCompaction) + "active_zone: {probe_reach_m: 0.01}\n");
}

TEST_F(CompactionErrors, NotABedFile) {
  const std::string plain = dir_.File("plain.h5");
  {
    io::H5File f = io::H5File::Create(plain);
    f.WriteVector("x", std::vector<double>{1, 2, 3});
  }
  ExpectStops(plain, 1.0, 20, plain);
  // A pass file is a result, not a bed.
  ExpectStops(TinySweep().paths.PassFile("h10mm_v1.5mps"), 1.0, 20, "h10mm_v1.5mps.h5");
}

TEST_F(CompactionErrors, TruncatedBedFile) {
  const std::string cut = dir_.File("cut.h5");
  fs::copy_file(TinyBed(), cut);
  fs::resize_file(cut, fs::file_size(cut) / 2);
  ExpectStops(cut, 1.0, 20, cut);
  const std::string text = dir_.File("text.h5");
  std::ofstream(text) << "seed: 3\n";
  ExpectStops(text, 1.0, 20, "not an HDF5 file");
}

}  // namespace
}  // namespace seedbed::scenario
