// Restart equivalence through the command a user runs: `seedbed run` for N steps gives the same
// bits as N/2 steps, then `seedbed run --resume` from the checkpoint it kept for N/2 more — the
// clump state, the contact sensor series and the energy series, with contacts (normal,
// tangential spring, rolling friction) alive across the checkpoint.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "seedbed/io/h5.h"
#include "seedbed/io/h5md.h"
#include "tests/fixtures/run_seedbed.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::cli {
namespace {

using io::testing::TempDir;
using seedbed::testing::RunSeedbed;
using seedbed::testing::WriteText;

// Six clumps thrown down onto the floor of a periodic slice: they reach it after about 150 steps
// and are still bouncing and rolling at the checkpoint (step 300).
constexpr const char* kConfig = R"(seed: 5
domain: {min: [0, 0, -0.01], max: [0.12, 0.08, 0.2], periodic: y}
time_step: {dt: 5.0e-5}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - {materials: [soil, soil], model: linear, params: {normal_stiffness: 1000}}
    - {materials: [soil, steel], model: linear, params: {normal_stiffness: 1000}}
particles:
  generate: {min: [0, 0, 0], max: [0.12, 0.08, 0.07], count: 6, velocity_mps: [0.2, 0, -1.0]}
geometry:
  - {name: bin, type: box, min: [0, 0, 0], max: [0.12, 0.08, 0.2], material: steel}
run: {steps: 600}
output: {file: out/run.h5}
sensors: {rate_hz: 2000}
)";

struct FinalState {
  std::int64_t step = 0;
  std::vector<double> position, orientation, velocity, angular_velocity;
  std::vector<double> floor_force, kinetic;
};

FinalState Read(const std::string& file) {
  io::H5File f = io::H5File::OpenRead(file);
  io::Group clumps = f.OpenGroup("particles/clumps");
  FinalState s;
  auto last = [&](const char* name) {
    const auto element = io::TimeElement<double>::Open(clumps, name);
    auto frame = element.Read(element.Frames() - 1);
    s.step = frame.step;
    return frame.value;
  };
  s.position = last("position");
  s.orientation = last("orientation");
  s.velocity = last("velocity");
  s.angular_velocity = last("angular_velocity");
  s.floor_force = f.ReadMatrix<double>("sensors/bin/z-/force", 3).data;
  s.kinetic = f.ReadVector<double>("sensors/energy/kinetic_translational");
  return s;
}

TEST(RunResume, ResumedRunEndsInTheSameBitsAsAnUninterruptedOne) {
  TempDir dir;
  WriteText(dir.File("run.yaml"), kConfig);
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"-q", "run", "run.yaml"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = RunSeedbed(args, dir.path(), dir.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  run({"--out", "out/whole.h5"});
  run({"--out", "out/split.h5", "--set", "run.steps=300", "--set", "output.keep_checkpoint=true",
       "--set", "output.checkpoint_interval_s=0.015"});
  run({"--out", "out/split.h5", "--resume"});

  const FinalState whole = Read(dir.File("out/whole.h5"));
  const FinalState split = Read(dir.File("out/split.h5"));
  EXPECT_EQ(whole.step, 600);
  EXPECT_EQ(split.step, 600);
  EXPECT_EQ(split.position, whole.position);
  EXPECT_EQ(split.orientation, whole.orientation);
  EXPECT_EQ(split.velocity, whole.velocity);
  EXPECT_EQ(split.angular_velocity, whole.angular_velocity);
  ASSERT_EQ(whole.floor_force.size(), 3u * 60);
  EXPECT_EQ(split.floor_force, whole.floor_force);
  EXPECT_EQ(split.kinetic, whole.kinetic);
  // The clumps touch the floor on both sides of the checkpoint (t = 0.015 s, sample 30).
  auto touches = [&](int from, int to) {
    for (int k = from; k < to; ++k) {
      if (whole.floor_force[3 * k + 2] != 0.0) return true;
    }
    return false;
  };
  EXPECT_TRUE(touches(0, 30));
  EXPECT_TRUE(touches(30, 60));
}

}  // namespace
}  // namespace seedbed::cli
