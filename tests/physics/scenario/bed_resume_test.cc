// `seedbed bed` stopped with Ctrl-C in the middle of the pluviation and continued with --resume
// makes the same bed, to the bit, as one uninterrupted run: the clods of the later batches, the
// settling and the contact history. The time step of a bed is derived from its first batch of
// clods, so a resumed run must take it from the checkpoint (it once compared the checkpoint's
// time step with the provisional one of an empty scene and refused to resume). Its result line
// reaches stdout and the log, and is printed once when the two are one file.
#include <gtest/gtest.h>

#include <filesystem>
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

struct BedState {
  std::vector<double> position, velocity, history;
  std::vector<std::int64_t> id;
};

BedState Read(const std::string& file) {
  io::H5File f = io::H5File::OpenRead(file);
  BedState s;
  s.position = f.ReadArray<double>("clumps/position").data;
  s.velocity = f.ReadArray<double>("clumps/velocity").data;
  s.history = f.ReadArray<double>("history/spheres/values").data;
  s.id = f.ReadArray<std::int64_t>("clumps/id").data;
  return s;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(BedResume, CtrlCThenResumeGivesTheBitsOfAnUninterruptedBed) {
  TempDir dir;
  const std::string config = dir.File("bed.yaml");
  seedbed::testing::WriteText(config, seedbed::testing::kTinyCompaction);
  // A checkpoint every 20 ms of simulated time: the first one shows the bed is in its loop (and
  // its Ctrl-C handler installed), well before the last of its batches.
  const std::string every = "output.checkpoint_interval_s=0.02";

  const std::string whole = dir.File("whole.h5");
  const auto r =
      RunSeedbed({"bed", config, "--set", every, "--threads", "1", "--out", whole}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The result line goes to stdout for scripts and is logged to stderr.
  const std::string result = "; solid fraction ";
  EXPECT_EQ(Count(r.out, result), 1) << r.out;
  EXPECT_EQ(Count(r.err, result), 1) << r.err;

  const std::string out = dir.File("resumed.h5");
  const std::string checkpoint = dir.File("resumed.run.checkpoint.h5");
  const auto run = seedbed::testing::InterruptSeedbed(
      {"bed", config, "--set", every, "--threads", "1", "--out", out}, dir.File("stopped.txt"),
      [&] { return fs::exists(checkpoint); }, 24);
  const std::string& stopped = run.log;
  ASSERT_TRUE(run.ready) << "no checkpoint within 24 s\n" << stopped;
  ASSERT_EQ(run.exit_code, 0) << stopped;
  ASSERT_FALSE(fs::exists(out)) << "the bed finished before the signal:\n" << stopped;
  EXPECT_NE(stopped.find("bed: rain"), std::string::npos) << stopped;
  EXPECT_NE(stopped.find("resume with --resume"), std::string::npos) << stopped;
  EXPECT_EQ(stopped.find("output: "), std::string::npos) << "a stopped bed names no output\n"
                                                         << stopped;

  // stdout and stderr to one file, as on a terminal: the result line once, not twice.
  const auto resumed =
      RunSeedbed({"bed", config, "--set", every, "--threads", "1", "--out", out, "--resume"},
                 dir.path(), {}, /*combined=*/true);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("resuming from"), std::string::npos) << resumed.out;
  EXPECT_EQ(Count(resumed.out, result), 1) << resumed.out;
  EXPECT_NE(resumed.out.find("output: " + out), std::string::npos) << resumed.out;
  ASSERT_TRUE(fs::exists(out));

  const BedState a = Read(whole), b = Read(out);
  ASSERT_GT(a.id.size(), 50u);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.history, b.history);
}

}  // namespace
}  // namespace seedbed::scenario
