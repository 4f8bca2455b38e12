#include "seedbed/io/h5md.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "seedbed/core/error.h"
#include "seedbed/core/version.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::io {
namespace {

using testing::TempDir;

std::vector<double> Frame(std::size_t n, double base) {
  std::vector<double> v(3 * n);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = base + static_cast<double>(i);
  return v;
}

TEST(H5md, HeaderAndBoxFollowH5mdLayout) {
  TempDir dir;
  const std::string path = dir.File("run.h5");
  {
    H5File f = H5File::Create(path);
    WriteH5mdHeader(f, {.author_name = "Soil Lab", .author_email = "lab@example.org"});
    Group clumps = f.CreateGroup("particles/clumps");
    const std::vector<double> edges{0.6, 0.3, 0.25};
    WriteH5mdBox(clumps, edges, {"none", "periodic", "none"});
    EXPECT_THROW(WriteH5mdBox(clumps, edges, {"none", "periodic"}), Error);
    EXPECT_THROW(WriteH5mdHeader(f, {.author_name = "again"}), Error);
  }
  H5File f = H5File::OpenRead(path);
  const H5mdHeader h = ReadH5mdHeader(f);
  EXPECT_EQ(h.version, (std::vector<std::int64_t>{1, 1}));
  EXPECT_EQ(h.author_name, "Soil Lab");
  EXPECT_EQ(h.author_email, "lab@example.org");
  EXPECT_EQ(h.creator_name, "seedbed");
  EXPECT_EQ(h.creator_version, kVersion);
  const Group box = f.OpenGroup("particles/clumps/box");
  EXPECT_EQ(box.Attribute<std::int64_t>("dimension"), 3);
  EXPECT_EQ(box.Attribute<std::vector<std::string>>("boundary"),
            (std::vector<std::string>{"none", "periodic", "none"}));
  EXPECT_EQ(f.ReadVector<double>("particles/clumps/box/edges", 3)[1], 0.3);
}

TEST(H5md, BoxAndHeaderValidation) {
  TempDir dir;
  H5File f = H5File::Create(dir.File("bad.h5"));
  Group g = f.CreateGroup("particles/a");
  const std::vector<double> edges{0.6, -1};
  try {
    WriteH5mdBox(g, edges, {"none", "none"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/particles/a/box: edges[1] = -1: must be > 0"),
              std::string::npos)
        << e.what();
  }
  const std::vector<double> ok{0.6, 0.3};
  EXPECT_THROW(WriteH5mdBox(g, ok, {"none", "wrapped"}), Error);
  EXPECT_THROW(WriteH5mdHeader(f, {}), Error);  // no author
}

TEST(H5md, TimeElementAppendsReadsAndReopens) {
  TempDir dir;
  const std::string path = dir.File("snap.h5");
  constexpr std::size_t kN = 5;
  {
    H5File f = H5File::Create(path);
    Group clumps = f.CreateGroup("particles/clumps");
    auto position = TimeElement<double>::Create(clumps, "position", {kN, 3}, {.unit = "m"});
    auto type = TimeElement<std::int32_t>::Create(clumps, "type", {kN});
    for (int i = 0; i < 3; ++i) {
      position.Append(100 * i, 0.005 * i, Frame(kN, 10.0 * i));
      const std::vector<std::int32_t> t(kN, i);
      type.Append(100 * i, 0.005 * i, t);
    }
    EXPECT_EQ(position.Frames(), 3u);
    EXPECT_EQ(position.FrameShape(), (std::vector<std::size_t>{kN, 3}));
    try {
      position.Append(200, 0.01, Frame(kN, 0));
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(
                    "/particles/clumps/position: step 200 is not after the last stored step 200"),
                std::string::npos)
          << e.what();
    }
    EXPECT_THROW(position.Append(300, 0.015, Frame(kN - 1, 0)), Error);
    EXPECT_THROW(TimeElement<double>::Create(clumps, "position", {kN, 3}), Error);
  }
  {
    H5File f = H5File::OpenRead(path);
    const Group clumps = f.OpenGroup("particles/clumps");
    const auto position = TimeElement<double>::Open(clumps, "position");
    EXPECT_EQ(position.Frames(), 3u);
    const auto frame = position.Read(1);
    EXPECT_EQ(frame.step, 100);
    EXPECT_EQ(frame.time, 0.005);
    EXPECT_EQ(frame.value, Frame(kN, 10.0));
    EXPECT_EQ(position.Steps(), (std::vector<std::int64_t>{0, 100, 200}));
    EXPECT_EQ(f.OpenDataset("particles/clumps/position/value").Attribute<std::string>("unit"), "m");
    EXPECT_EQ(f.OpenDataset("particles/clumps/position/time").Attribute<std::string>("unit"), "s");
    EXPECT_EQ(f.OpenDataset("particles/clumps/position/value").Shape(),
              (std::vector<std::size_t>{3, kN, 3}));
    EXPECT_THROW(position.Read(3), Error);
    EXPECT_EQ(TimeElement<std::int32_t>::Open(clumps, "type").Read(2).value,
              std::vector<std::int32_t>(kN, 2));
    EXPECT_THROW(TimeElement<std::int32_t>::Open(clumps, "position"), Error);
  }
  {
    // Restart from a checkpoint taken at step 100: frame 200 is dropped, the run continues.
    H5File f = H5File::OpenReadWrite(path);
    Group clumps = f.OpenGroup("particles/clumps");
    auto position = TimeElement<double>::Open(clumps, "position");
    position.TruncateAfterStep(100);
    EXPECT_EQ(position.Frames(), 2u);
    position.Append(150, 0.0075, Frame(kN, 99));
    EXPECT_EQ(position.Steps(), (std::vector<std::int64_t>{0, 100, 150}));
    EXPECT_EQ(position.Read(2).value, Frame(kN, 99));
  }
}

TEST(H5md, InterruptedAppendIsRepairedOnReopen) {
  TempDir dir;
  const std::string path = dir.File("partial.h5");
  constexpr std::size_t kN = 2;
  {
    H5File f = H5File::Create(path);
    auto position = TimeElement<double>::Create(f, "position", {kN, 3});
    position.Append(1, 0.1, Frame(kN, 0));
    position.Append(2, 0.2, Frame(kN, 1));
    // A crash after `value` grew but before `time` and `step` did.
    auto value = Series<double>::Open(f, "position/value");
    const auto junk = Frame(kN, -1);
    value.AppendRow(junk);
  }
  H5File f = H5File::OpenReadWrite(path);
  auto position = TimeElement<double>::Open(f, "position");
  EXPECT_EQ(position.Frames(), 2u);
  position.Append(3, 0.3, Frame(kN, 7));
  EXPECT_EQ(position.Frames(), 3u);
  EXPECT_EQ(f.OpenDataset("position/value").Shape()[0], 3u);
  EXPECT_EQ(f.ReadVector<std::int64_t>("position/step"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(position.Read(2).value, Frame(kN, 7));
}

}  // namespace
}  // namespace seedbed::io
