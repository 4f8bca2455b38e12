// `seedbed compact` stopped with Ctrl-C in its probe phase and continued with --resume gives
// the bits of an uninterrupted pass, with the probe phase on its own time step
// (probes.time_step: probe_speed, scenario/compaction.h): the checkpoint holds a step other than
// the roller phase's, and the resumed run must continue with it. The resumed pass reports the
// steps of the whole pass.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "seedbed/io/h5.h"
#include "tests/fixtures/run_seedbed.h"
#include "tests/fixtures/tiny_compaction.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::scenario {
namespace {

namespace fs = std::filesystem;
using io::testing::TempDir;
using seedbed::testing::RunSeedbed;

struct PassState {
  std::vector<double> fn, probe_force, sc;
  double probe_dt = 0, dt = 0;
  std::int64_t steps = 0, summary_steps = 0;
  double wall_s = 0;
};

PassState Read(const std::string& file) {
  io::H5File f = io::H5File::OpenRead(file);
  PassState s;
  s.fn = f.ReadArray<double>("compaction/roller/Fn").data;
  s.probe_force = f.ReadArray<double>("compaction/probes/force").data;
  s.sc = f.ReadArray<double>("compaction/probes/SC").data;
  s.probe_dt = f.OpenGroup("compaction").Attribute<double>("probe_dt_s");
  s.dt = f.OpenGroup("input").Attribute<double>("dt_s");
  s.steps = f.OpenGroup("compaction").Attribute<std::int64_t>("steps");
  s.wall_s = f.OpenGroup("compaction").Attribute<double>("wall_s");
  s.summary_steps = f.OpenGroup("summary").Attribute<std::int64_t>("steps");
  return s;
}

// The phase recorded in a checkpoint of `compact` (0 = roller, 1 = probes), -1 if unreadable.
int CheckpointPhase(const std::string& path) {
  if (!fs::exists(path)) return -1;
  try {
    io::H5File f = io::H5File::OpenRead(path);
    return static_cast<int>(f.OpenGroup("extra/scenario").Attribute<std::int64_t>("phase"));
  } catch (const std::exception&) {
    return -1;
  }
}

// `args` run twice: uninterrupted into whole.h5, and into resumed.h5 stopped with Ctrl-C once
// `stop_when(phase of its checkpoint)` holds and then continued with --resume. Checks that the
// stop came before the result and that the resume took the checkpoint; the logs are returned for
// the caller's own checks.
struct WholeAndResumed {
  std::string whole, resumed;          // the two pass files
  std::string whole_log, stopped_log;  // stderr of the whole run, the stopped run's log
};
WholeAndResumed RunWholeAndResumed(const TempDir& dir, const std::vector<std::string>& args,
                                   const std::function<bool(int)>& stop_when) {
  WholeAndResumed out{dir.File("whole.h5"), dir.File("resumed.h5"), {}, {}};
  std::vector<std::string> whole_args = args;
  whole_args.insert(whole_args.end(), {"--out", out.whole});
  const auto r = RunSeedbed(whole_args, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  out.whole_log = r.err;

  const std::string checkpoint = dir.File("resumed.checkpoint.h5");
  std::vector<std::string> stop_args = args;
  stop_args.insert(stop_args.end(), {"--out", out.resumed});
  const auto run = seedbed::testing::InterruptSeedbed(
      stop_args, dir.File("stopped.txt"), [&] { return stop_when(CheckpointPhase(checkpoint)); },
      30);
  out.stopped_log = run.log;
  EXPECT_TRUE(run.ready) << "no such checkpoint within 30 s\n" << run.log;
  EXPECT_EQ(run.exit_code, 0) << run.log;
  EXPECT_FALSE(fs::exists(out.resumed) && io::H5File::OpenRead(out.resumed).Exists("compaction"))
      << "the pass finished before the signal:\n"
      << run.log;

  std::vector<std::string> resume_args = args;
  resume_args.insert(resume_args.end(), {"--out", out.resumed, "--resume"});
  const auto resumed = RunSeedbed(resume_args, dir.path());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming from"), std::string::npos) << resumed.err;
  return out;
}

TEST(CompactResume, CtrlCInTheProbePhaseThenResumeGivesTheBitsOfAnUninterruptedPass) {
  TempDir dir;
  const std::string config = dir.File("compact.yaml");
  seedbed::testing::WriteText(config, seedbed::testing::kTinyCompaction);
  const std::string bed = seedbed::testing::TinyBed();
  // A slow, long stroke, so that the probe phase lasts long enough to be interrupted, and a
  // checkpoint every 10 ms of simulated time.
  const std::vector<std::string> args = {"compact",   config,
                                         "--bed",     bed,
                                         "--speed",   "1.5",
                                         "--depth",   "20",
                                         "--threads", "1",
                                         "--set",     "probes.speed_mps=0.1",
                                         "--set",     "probes.depth_m=0.04",
                                         "--set",     "output.checkpoint_interval_s=0.01",
                                         "--set",     "probes.time_step=probe_speed"};

  const WholeAndResumed runs = RunWholeAndResumed(dir, args, [](int phase) { return phase == 1; });
  ASSERT_FALSE(::testing::Test::HasFailure());
  EXPECT_NE(runs.whole_log.find("probe phase time step"), std::string::npos) << runs.whole_log;
  const std::string& stopped = runs.stopped_log;
  EXPECT_NE(stopped.find("resume with --resume"), std::string::npos) << stopped;
  EXPECT_EQ(stopped.find("Fn0 ="), std::string::npos) << "a stopped pass reports no result\n"
                                                      << stopped;
  EXPECT_EQ(stopped.find("output: "), std::string::npos) << stopped;

  const PassState a = Read(runs.whole), b = Read(runs.resumed);
  EXPECT_NE(a.probe_dt, a.dt) << "the probe phase should run on a step of its own";
  EXPECT_EQ(a.probe_dt, b.probe_dt);
  ASSERT_FALSE(a.probe_force.empty());
  EXPECT_EQ(a.fn, b.fn);
  EXPECT_EQ(a.probe_force, b.probe_force);
  EXPECT_EQ(a.sc, b.sc);
  // The resumed pass reports the steps of the whole pass, not those after the resume.
  EXPECT_GT(a.steps, 0);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.summary_steps, b.summary_steps);
  EXPECT_EQ(a.steps, a.summary_steps);
  EXPECT_GT(b.wall_s, 0);
}

// With the active zone (scenario/active_zone.h) the held clumps are not in the checkpoint; the
// resumed run sets the zone again from the same state, so it continues bit for bit.
TEST(CompactResume, CtrlCThenResumeWithTheActiveZoneGivesTheBitsOfAnUninterruptedPass) {
  TempDir dir;
  const std::string config = dir.File("compact.yaml");
  seedbed::testing::WriteText(
      config,
      std::string(seedbed::testing::kTinyCompaction) +
          "active_zone: {roller_behind_m: 0.1, roller_ahead_m: 0.2, probe_reach_m: 0.05}\n");
  const std::string bed = seedbed::testing::TinyBed();
  const std::vector<std::string> args = {
      "compact", config, "--bed",     bed, "--speed", "1.5",
      "--depth", "20",   "--threads", "1", "--set",   "output.checkpoint_interval_s=0.01"};
  const WholeAndResumed runs = RunWholeAndResumed(dir, args, [](int phase) { return phase >= 0; });
  ASSERT_FALSE(::testing::Test::HasFailure());
  EXPECT_NE(runs.whole_log.find("active zone: "), std::string::npos) << runs.whole_log;
  const PassState a = Read(runs.whole), b = Read(runs.resumed);
  ASSERT_FALSE(a.probe_force.empty());
  EXPECT_EQ(a.fn, b.fn);
  EXPECT_EQ(a.probe_force, b.probe_force);
  EXPECT_EQ(a.sc, b.sc);
  EXPECT_EQ(a.steps, b.steps);
}

}  // namespace
}  // namespace seedbed::scenario
