#include "seedbed/io/xdmf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "seedbed/core/error.h"
#include "seedbed/io/h5md.h"
#include "tests/unit/io/temp_dir.h"
#include "tests/unit/io/xml_lite.h"

namespace seedbed::io {
namespace {

using testing::TempDir;
using testing::XmlElement;
using testing::XmlReader;

constexpr std::size_t kN = 4;
constexpr std::size_t kFrames = 3;

std::vector<std::size_t> ParseDims(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::size_t> dims;
  std::size_t d;
  while (in >> d) dims.push_back(d);
  return dims;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A snapshot file: time-dependent position, velocity and speed, static radius and type.
void WriteSnapshots(const std::string& path) {
  H5File f = H5File::Create(path);
  WriteH5mdHeader(f, {.author_name = "test"});
  Group clumps = f.CreateGroup("particles/clumps");
  auto position = TimeElement<double>::Create(clumps, "position", {kN, 3}, {.unit = "m"});
  auto velocity = TimeElement<double>::Create(clumps, "velocity", {kN, 3}, {.unit = "m s-1"});
  auto speed = TimeElement<double>::Create(clumps, "speed", {kN});
  for (std::size_t i = 0; i < kFrames; ++i) {
    std::vector<double> p(3 * kN), v(3 * kN), s(kN);
    for (std::size_t k = 0; k < 3 * kN; ++k) {
      p[k] = 0.01 * static_cast<double>(k + i);
      v[k] = 0.1 * static_cast<double>(i);
    }
    for (std::size_t k = 0; k < kN; ++k) s[k] = 0.1 * static_cast<double>(i) * std::sqrt(3.0);
    const auto step = static_cast<std::int64_t>(1000 * i);
    const double time = 0.05 * static_cast<double>(i) + 1.0 / 3.0;
    position.Append(step, time, p);
    velocity.Append(step, time, v);
    speed.Append(step, time, s);
  }
  clumps.WriteVector("radius", std::vector<double>{0.004, 0.005, 0.006, 0.0075});
  clumps.WriteVector("type", std::vector<std::uint8_t>{0, 1, 2, 4});
  clumps.WriteVector("id", std::vector<std::int64_t>{10, 11, 12, 13});
}

const XdmfParticles kSpec{
    .grid_name = "clumps",
    .position = "/particles/clumps/position",
    .attributes = {{"velocity", "/particles/clumps/velocity"},
                   {"speed", "/particles/clumps/speed"},
                   {"radius", "/particles/clumps/radius"},
                   {"type", "/particles/clumps/type"},
                   {"id", "/particles/clumps/id"}},
};

// Checks an HDF DataItem against the dataset it names and returns that dataset's shape.
std::vector<std::size_t> CheckHdfItem(const XmlElement& item, const H5File& h5,
                                      const std::string& expected_file) {
  EXPECT_EQ(item.Attr("Format"), "HDF");
  std::string ref = item.text;
  ref.erase(0, ref.find_first_not_of(" \n\t"));
  ref.erase(ref.find_last_not_of(" \n\t") + 1);
  const auto colon = ref.find(':');
  EXPECT_NE(colon, std::string::npos) << ref;
  EXPECT_EQ(ref.substr(0, colon), expected_file);
  const Dataset d = h5.OpenDataset(ref.substr(colon + 1));
  EXPECT_EQ(ParseDims(item.Attr("Dimensions")), d.Shape()) << ref;
  const ElementType t = d.Type();
  EXPECT_EQ(item.Attr("Precision"), std::to_string(t.size)) << ref;
  const std::string& number = item.Attr("NumberType");
  if (t.type_class == ElementType::Class::kFloat) {
    EXPECT_EQ(number, "Float");
  } else if (t.size == 1) {
    EXPECT_EQ(number, t.is_signed ? "Char" : "UChar");
  } else {
    EXPECT_EQ(number, t.is_signed ? "Int" : "UInt");
  }
  return d.Shape();
}

// Checks a DataItem (plain HDF or a HyperSlab of frame `frame`) and returns the shape it yields.
std::vector<std::size_t> CheckItem(const XmlElement& item, const H5File& h5, std::size_t frame,
                                   const std::string& expected_file) {
  if (!item.attributes.contains("ItemType")) return CheckHdfItem(item, h5, expected_file);
  EXPECT_EQ(item.Attr("ItemType"), "HyperSlab");
  EXPECT_EQ(item.children.size(), 2u);
  const XmlElement& selection = *item.children[0];
  const XmlElement& source = *item.children[1];
  const auto full = CheckHdfItem(source, h5, expected_file);
  const auto sel_dims = ParseDims(selection.Attr("Dimensions"));
  EXPECT_EQ(sel_dims, (std::vector<std::size_t>{3, full.size()}));
  const auto sel = ParseDims(selection.text);
  EXPECT_EQ(sel.size(), 3 * full.size());
  if (sel.size() != 3 * full.size()) return {};
  const std::size_t r = full.size();
  std::vector<std::size_t> result;
  for (std::size_t k = 0; k < r; ++k) {
    const std::size_t start = sel[k], stride = sel[r + k], count = sel[2 * r + k];
    EXPECT_EQ(stride, 1u);
    EXPECT_LE(start + count, full[k]) << "hyperslab outside the dataset";
    if (k == 0) {
      EXPECT_EQ(start, frame);
      EXPECT_EQ(count, 1u);
    } else {
      EXPECT_EQ(start, 0u);
      EXPECT_EQ(count, full[k]);
      result.push_back(count);
    }
  }
  EXPECT_EQ(ParseDims(item.Attr("Dimensions")), result);
  return result;
}

TEST(Xdmf, TemporalCollectionMatchesTheHdf5File) {
  TempDir dir;
  const std::string h5_path = dir.File("snap.h5");
  const std::string xdmf_path = dir.File("snap.xdmf");
  WriteSnapshots(h5_path);
  const H5File h5 = H5File::OpenRead(h5_path);
  WriteXdmf(xdmf_path, h5, kSpec);

  const auto root = XmlReader::Parse(ReadText(xdmf_path));
  EXPECT_EQ(root->name, "Xdmf");
  EXPECT_EQ(root->Attr("Version"), "3.0");
  const XmlElement& collection = root->Child("Domain").Child("Grid");
  EXPECT_EQ(collection.Attr("GridType"), "Collection");
  EXPECT_EQ(collection.Attr("CollectionType"), "Temporal");
  const auto grids = collection.Children("Grid");
  ASSERT_EQ(grids.size(), kFrames);
  const auto times = h5.ReadVector<double>("particles/clumps/position/time");
  for (std::size_t f = 0; f < kFrames; ++f) {
    const XmlElement& g = *grids[f];
    EXPECT_EQ(g.Attr("GridType"), "Uniform");
    EXPECT_EQ(std::strtod(g.Child("Time").Attr("Value").c_str(), nullptr), times[f]);
    const XmlElement& topo = g.Child("Topology");
    EXPECT_EQ(topo.Attr("TopologyType"), "Polyvertex");
    EXPECT_EQ(topo.Attr("NumberOfElements"), std::to_string(kN));
    const XmlElement& geo = g.Child("Geometry");
    EXPECT_EQ(geo.Attr("GeometryType"), "XYZ");
    EXPECT_EQ(CheckItem(geo.Child("DataItem"), h5, f, "snap.h5"),
              (std::vector<std::size_t>{kN, 3}));
    const auto attrs = g.Children("Attribute");
    ASSERT_EQ(attrs.size(), 5u);
    const std::vector<std::pair<std::string, std::string>> expected{{"velocity", "Vector"},
                                                                    {"speed", "Scalar"},
                                                                    {"radius", "Scalar"},
                                                                    {"type", "Scalar"},
                                                                    {"id", "Scalar"}};
    for (std::size_t a = 0; a < attrs.size(); ++a) {
      EXPECT_EQ(attrs[a]->Attr("Name"), expected[a].first);
      EXPECT_EQ(attrs[a]->Attr("AttributeType"), expected[a].second);
      EXPECT_EQ(attrs[a]->Attr("Center"), "Node");
      const auto shape = CheckItem(attrs[a]->Child("DataItem"), h5, f, "snap.h5");
      ASSERT_FALSE(shape.empty());
      EXPECT_EQ(shape[0], kN);
    }
  }
  // Written atomically: no temporary left next to it.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 2u);
}

TEST(Xdmf, RefersToTheHdf5FileRelativeToTheSidecar) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "view");
  WriteSnapshots(dir.File("snap.h5"));
  const H5File h5 = H5File::OpenRead(dir.File("snap.h5"));
  const std::string xdmf_path = (dir.path() / "view" / "snap.xdmf").string();
  WriteXdmf(xdmf_path, h5, {.position = "/particles/clumps/position"});
  const auto root = XmlReader::Parse(ReadText(xdmf_path));
  const XmlElement& grid = *root->Child("Domain").Child("Grid").Children("Grid").at(0);
  CheckItem(grid.Child("Geometry").Child("DataItem"), h5, 0, "../snap.h5");
}

// A second segment, as a run writes when clumps are added: `n` particles in `group`, frames at
// the given times.
void AppendSegment(const std::string& path, const std::string& group, std::size_t n,
                   const std::vector<double>& times) {
  H5File f = H5File::OpenReadWrite(path);
  Group g = f.CreateGroup(group);
  auto position = TimeElement<double>::Create(g, "position", {n, 3}, {.unit = "m"});
  for (std::size_t i = 0; i < times.size(); ++i) {
    position.Append(static_cast<std::int64_t>(10000 + 1000 * i), times[i],
                    std::vector<double>(3 * n, 0.5));
  }
  std::vector<double> radius(n, 0.004);
  g.WriteVector("radius", radius);
}

TEST(Xdmf, SegmentsOfDifferentCountsPlayAsOneTemporalCollection) {
  TempDir dir;
  const std::string h5_path = dir.File("run.h5");
  WriteSnapshots(h5_path);  // 3 frames of 4 particles, t = 1/3 .. 1/3 + 0.1
  AppendSegment(h5_path, "particles/clumps_1", 7, {0.5, 0.55});
  AppendSegment(h5_path, "particles/clumps_2", 9, {});  // dropped again on a resume
  AppendSegment(h5_path, "particles/clumps_3", 2, {0.6});
  const H5File h5 = H5File::OpenRead(h5_path);
  const std::vector<XdmfParticles> segments{
      {.grid_name = "clumps",
       .position = "/particles/clumps/position",
       .attributes = {{"radius", "/particles/clumps/radius"}}},
      {.grid_name = "clumps_1",
       .position = "/particles/clumps_1/position",
       .attributes = {{"radius", "/particles/clumps_1/radius"}}},
      {.grid_name = "clumps_2", .position = "/particles/clumps_2/position"},
      {.grid_name = "clumps_3",
       .position = "/particles/clumps_3/position",
       .attributes = {{"radius", "/particles/clumps_3/radius"}}}};
  const std::string xdmf_path = dir.File("run.xdmf");
  WriteXdmf(xdmf_path, h5, segments);

  const auto root = XmlReader::Parse(ReadText(xdmf_path));
  const XmlElement& collection = root->Child("Domain").Child("Grid");
  EXPECT_EQ(collection.Attr("Name"), "clumps");
  EXPECT_EQ(collection.Attr("CollectionType"), "Temporal");
  const auto grids = collection.Children("Grid");
  ASSERT_EQ(grids.size(), 6u);
  const std::vector<std::size_t> counts{kN, kN, kN, 7, 7, 2};
  const std::vector<std::string> groups{"clumps",   "clumps",   "clumps",
                                        "clumps_1", "clumps_1", "clumps_3"};
  const std::vector<std::size_t> frame_in_group{0, 1, 2, 0, 1, 0};
  double previous = -1;
  for (std::size_t f = 0; f < grids.size(); ++f) {
    const XmlElement& g = *grids[f];
    const double t = std::strtod(g.Child("Time").Attr("Value").c_str(), nullptr);
    EXPECT_GT(t, previous) << "frame " << f;
    previous = t;
    EXPECT_EQ(g.Child("Topology").Attr("NumberOfElements"), std::to_string(counts[f]));
    EXPECT_EQ(CheckItem(g.Child("Geometry").Child("DataItem"), h5, frame_in_group[f], "run.h5"),
              (std::vector<std::size_t>{counts[f], 3}));
    const XmlElement& source = *g.Child("Geometry").Child("DataItem").children.at(1);
    EXPECT_NE(source.text.find("/particles/" + groups[f] + "/position/value"), std::string::npos)
        << source.text;
    const auto attrs = g.Children("Attribute");
    ASSERT_EQ(attrs.size(), 1u);
    EXPECT_EQ(CheckItem(attrs[0]->Child("DataItem"), h5, frame_in_group[f], "run.h5"),
              (std::vector<std::size_t>{counts[f]}));
  }
}

TEST(Xdmf, SegmentsOutOfTimeOrderAreAnError) {
  TempDir dir;
  const std::string h5_path = dir.File("run.h5");
  WriteSnapshots(h5_path);  // last frame at t = 1/3 + 0.1
  AppendSegment(h5_path, "particles/clumps_1", 5, {0.4, 0.5});
  const H5File h5 = H5File::OpenRead(h5_path);
  const std::vector<XdmfParticles> segments{{.position = "/particles/clumps/position"},
                                            {.position = "/particles/clumps_1/position"}};
  try {
    WriteXdmf(dir.File("run.xdmf"), h5, segments);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "/particles/clumps_1/position: its first frame (t = 0.4 s) does not follow"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("run.xdmf")));
}

TEST(Xdmf, InconsistentShapesAreErrorsNamingTheDataset) {
  TempDir dir;
  const std::string h5_path = dir.File("bad.h5");
  WriteSnapshots(h5_path);
  {
    H5File f = H5File::OpenReadWrite(h5_path);
    f.WriteVector("particles/clumps/short", std::vector<double>{1, 2, 3});
    auto other = TimeElement<double>::Create(f, "particles/clumps/late", {kN});
    for (std::size_t i = 0; i < kFrames; ++i) {
      other.Append(static_cast<std::int64_t>(1000 * i + 1), 0.0, std::vector<double>(kN, 0.0));
    }
    f.WriteMatrix("particles/flat/position/value", std::vector<double>(2 * kN), 1, 2 * kN);
    f.WriteVector("particles/flat/position/step", std::vector<std::int64_t>{0});
    f.WriteVector("particles/flat/position/time", std::vector<double>{0});
  }
  const H5File h5 = H5File::OpenRead(h5_path);
  const auto message = [&](const XdmfParticles& spec) -> std::string {
    try {
      WriteXdmf(dir.File("bad.xdmf"), h5, spec);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string pos = "/particles/clumps/position";
  EXPECT_NE(message({.position = pos, .attributes = {{"r", "/particles/clumps/short"}}})
                .find("/particles/clumps/short: attribute 'r' has shape 3, expected 4 particles"),
            std::string::npos);
  EXPECT_NE(message({.position = pos, .attributes = {{"late", "/particles/clumps/late"}}})
                .find("/particles/clumps/late: its steps differ from the positions' steps"),
            std::string::npos);
  EXPECT_NE(message({.position = "/particles/flat/position"}).find("must be frames x N x 3"),
            std::string::npos);
  EXPECT_NE(message({.position = "/particles/none"}).find("position element not found"),
            std::string::npos);
  EXPECT_NE(message({.position = pos, .attributes = {{"x", "/particles/clumps/nothing"}}})
                .find("/particles/clumps/nothing: dataset not found"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.xdmf")));
}

}  // namespace
}  // namespace seedbed::io
