// SnapshotWriter: a run whose clump count changes (pluviation adds clumps rain by rain) keeps
// each count in its own H5MD groups and describes all of them in the one .xdmf sidecar, in time
// order, so that ParaView plays the whole run from one file.
#include "seedbed/io/snapshot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/fixtures/run_seedbed.h"
#include "tests/fixtures/world_fixtures.h"
#include "tests/unit/io/temp_dir.h"
#include "tests/unit/io/xml_lite.h"

namespace seedbed::io {
namespace {

using seedbed::testing::BoxOptions;
using seedbed::testing::ReadText;
using seedbed::testing::SingleMaterialSetup;
using seedbed::testing::SphereSpec;
using seedbed::testing::SpringDashpot;
using testing::TempDir;
using testing::XmlElement;
using testing::XmlReader;

TEST(Snapshot, ClumpsAddedMidRunGoToNewGroupsAndTheOneSidecar) {
  TempDir dir;
  SpringDashpot model;
  dynamics::World world(BoxOptions(1e-4, Vec3(-1, -1, -1), Vec3(1, 1, 1)),
                        SingleMaterialSetup(&model));
  world.AddClump(SphereSpec(Vec3(0, 0, 0), 0.01));
  world.AddClump(SphereSpec(Vec3(0.1, 0, 0), 0.01));
  const std::string h5_path = dir.File("run.h5");
  {
    H5File file = H5File::Create(h5_path);
    SnapshotWriter writer(file, dir.File("run"));
    writer.Write(world);  // 2 spheres
    world.Step();
    writer.Write(world);
    world.AddClump(SphereSpec(Vec3(0.2, 0, 0), 0.01));  // a rain: 3 spheres from here on
    world.Step();
    writer.Write(world);
    world.Step();
    writer.Write(world);
    world.Step();
    writer.Write(world);
    writer.WriteSidecars();
    EXPECT_EQ(writer.frames(), 5u);
  }
  const H5File h5 = H5File::OpenRead(h5_path);
  EXPECT_EQ(h5.ReadVector<double>("particles/spheres/position/time").size(), 2u);
  EXPECT_EQ(h5.ReadVector<double>("particles/spheres_1/position/time").size(), 3u);
  // One sidecar, no run_1.xdmf.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    files.push_back(e.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"run.h5", "run.xdmf"}));

  const auto root = XmlReader::Parse(ReadText(dir.File("run.xdmf")));
  const XmlElement& collection = root->Child("Domain").Child("Grid");
  EXPECT_EQ(collection.Attr("Name"), "spheres");
  const auto grids = collection.Children("Grid");
  ASSERT_EQ(grids.size(), 5u);
  const std::vector<std::string> counts{"2", "2", "3", "3", "3"};
  double previous = -1;
  for (std::size_t f = 0; f < grids.size(); ++f) {
    EXPECT_EQ(grids[f]->Child("Topology").Attr("NumberOfElements"), counts[f]) << "frame " << f;
    const double t = std::strtod(grids[f]->Child("Time").Attr("Value").c_str(), nullptr);
    EXPECT_GT(t, previous);
    previous = t;
    const std::string group = f < 2 ? "spheres" : "spheres_1";
    const XmlElement& source = *grids[f]->Child("Geometry").Child("DataItem").children.at(1);
    EXPECT_NE(source.text.find("/particles/" + group + "/position/value"), std::string::npos)
        << source.text;
    std::vector<std::string> names;
    for (const auto* a : grids[f]->Children("Attribute")) names.push_back(a->Attr("Name"));
    EXPECT_EQ(names, (std::vector<std::string>{"radius", "clump_type", "velocity", "speed"}));
  }
}

}  // namespace
}  // namespace seedbed::io
