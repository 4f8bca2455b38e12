// docs/config.md against the code, so the reference cannot silently rot:
//   * configs/reference.yaml (every documented key in one scene) loads through Scene::FromConfig
//     and the sections of `seedbed run` with no unknown key, and runs through the binary;
//   * every key of its resolved config (the document with every default the code filled in, as
//     stored in the output file) has a row in docs/config.md, and every row's key is read by one
//     of the reference runs; keys below contact.pairs[].params are looked up in the plugin
//     READMEs instead;
//   * every default written in `code` in the tables equals the value the code fills in when the
//     key is absent (a minimal config that gives only the required keys).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/run_context.h"
#include "seedbed/scenario/scene.h"
#include "seedbed/sensors/recorder.h"
#include "tests/fixtures/run_seedbed.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::scenario {
namespace {

using io::testing::TempDir;
using seedbed::testing::RunSeedbed;
using seedbed::testing::WriteText;

const std::filesystem::path kSource = SEEDBED_SOURCE_DIR;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// `x` -> x when the cell is exactly one code span, else nothing.
std::optional<std::string> CodeSpan(const std::string& cell) {
  const std::string c = Trim(cell);
  if (c.size() < 2 || c.front() != '`' || c.back() != '`') return std::nullopt;
  if (std::count(c.begin(), c.end(), '`') != 2) return std::nullopt;
  return c.substr(1, c.size() - 2);
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, '|')) cells.push_back(cell);
  return cells;  // cells[0] is the text before the first '|'
}

struct Row {
  std::string key;
  std::optional<std::string> literal_default;
};

// Table rows "| `key` | unit | default | bounds | example |" of docs/config.md.
std::map<std::string, Row> DocumentedRows() {
  std::map<std::string, Row> rows;
  std::ifstream in(kSource / "docs" / "config.md");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const auto cells = Cells(line);
    if (cells.size() < 6) continue;
    const auto key = CodeSpan(cells[1]);
    if (!key) continue;
    EXPECT_EQ(rows.count(*key), 0u) << "documented twice: " << *key;
    rows[*key] = {*key, CodeSpan(cells[3])};
  }
  return rows;
}

// Names in code spans of the table rows of plugins/*/README.md (the models' parameters).
std::set<std::string> PluginParameterNames() {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "plugins")) {
    const auto readme = entry.path() / "README.md";
    if (!std::filesystem::exists(readme)) continue;
    std::ifstream in(readme);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("| `", 0) != 0) continue;
      const auto cells = Cells(line);
      const std::string first = Trim(cells.at(1));
      names.insert(first.substr(1, first.find('`', 1) - 1));
    }
  }
  return names;
}

// Every node of a resolved config under two names: `typed`, where an element of `geometry` is
// geometry[<its type>], and `generic`, where every list element is []; material names are
// <name>. Leaves are scalars, lists of scalars, empty mappings and the params mappings.
struct Node {
  std::string typed;
  std::string generic;
  YAML::Node value;
  bool leaf;
};

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

bool IsParams(const std::string& generic) { return generic == "contact.pairs[].params"; }

void Walk(const YAML::Node& node, const std::string& typed, const std::string& generic,
          std::vector<Node>& out, std::vector<std::string>& params) {
  const bool scalars =
      node.IsSequence() &&
      std::all_of(node.begin(), node.end(), [](const YAML::Node& e) { return e.IsScalar(); });
  const bool leaf =
      node.IsMap() ? node.size() == 0 || IsParams(generic) : !node.IsSequence() || scalars;
  if (!typed.empty()) out.push_back({typed, generic, node, leaf});
  if (IsParams(generic)) {
    for (const auto& kv : node) params.push_back(kv.first.Scalar());
    return;
  }
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = generic == "materials" ? "<name>" : kv.first.Scalar();
      Walk(kv.second, Join(typed, key), Join(generic, key), out, params);
    }
  } else if (node.IsSequence() && !scalars) {
    for (const auto& element : node) {
      std::string element_typed = typed + "[]";
      if (generic == "geometry") {
        element_typed = typed + "[" + (element["type"] ? element["type"].Scalar() : "plane") + "]";
      }
      Walk(element, element_typed, generic + "[]", out, params);
    }
  }
}

struct Resolved {
  std::vector<Node> nodes;
  std::vector<std::string> params;
};

Resolved ResolvedConfigOf(const std::filesystem::path& output) {
  io::H5File f = io::H5File::OpenRead(output.string());
  Resolved r;
  Walk(YAML::Load(f.ReadString("input/config")), "", "", r.nodes, r.params);
  return r;
}

bool SameValue(const YAML::Node& a, const YAML::Node& b) {
  if (a.IsScalar() && b.IsScalar()) {
    try {
      const double x = a.as<double>(), y = b.as<double>();
      return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x));
    } catch (const YAML::Exception&) {
      return a.Scalar() == b.Scalar();
    }
  }
  if (a.IsSequence() && b.IsSequence()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!SameValue(a[i], b[i])) return false;
    }
    return true;
  }
  if (a.IsMap() && b.IsMap()) return a.size() == 0 && b.size() == 0;
  return false;
}

// Runs `seedbed run` and returns the output file (which must exist).
std::filesystem::path RunOk(const std::vector<std::string>& args, const TempDir& dir,
                            const std::filesystem::path& cwd, const std::string& output) {
  std::vector<std::string> all = {"-q", "run"};
  all.insert(all.end(), args.begin(), args.end());
  const auto r = RunSeedbed(all, dir.path(), cwd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return output;
}

// The reference config and the alternatives it cannot hold at the same time.
std::vector<Resolved> ReferenceRuns(const TempDir& dir) {
  const std::vector<std::vector<std::string>> variants = {
      {},
      {"--set",
       "time_step={rayleigh_fraction: 0.2, steps_per_contact: 20, reference_speed_mps: 1.0}"},
      {"--set", "run={duration_s: 0.00035, warmup_steps: 0}"},
      {"--set", "particles.generate.scale={distribution: fixed, value: 1.0}"},
  };
  std::vector<Resolved> runs;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string out = dir.File("reference_" + std::to_string(i) + ".h5");
    std::vector<std::string> args = {"configs/reference.yaml", "--out", out};
    args.insert(args.end(), variants[i].begin(), variants[i].end());
    runs.push_back(ResolvedConfigOf(RunOk(args, dir, kSource, out)));
  }
  return runs;
}

TEST(ConfigReference, TheReferenceConfigLoadsWithEveryKeyRead) {
  const Config root = Config::LoadFile(
      (kSource / "configs" / "reference.yaml").string(),
      {"particles.import.file=" + (kSource / "configs" / "reference_clumps.csv").string()});
  auto scene = Scene::FromConfig(root);
  OutputOptions::FromConfig(root.ChildOrEmpty("output"));
  sensors::RecorderOptions::FromConfig(root.ChildOrEmpty("sensors"));
  const Config run = root.ChildOrEmpty("run");
  EXPECT_EQ(run.Get<long>("steps", 0), 35);
  EXPECT_EQ(run.Get<long>("warmup_steps", 0), 10);
  EXPECT_NO_THROW(root.CheckAllUsed());
  EXPECT_EQ(scene->world().store().NumClumps(), 9u);  // 3 imported, 6 generated
  std::vector<std::string> names;
  for (const auto& g : scene->world().geometries()) names.push_back(g.name);
  EXPECT_EQ(names, (std::vector<std::string>{"floor", "bin/x-", "bin/x+", "roller", "probe"}));
  EXPECT_EQ(scene->world().dt(), 1.0e-5);
}

TEST(ConfigReference, EveryResolvedKeyIsDocumentedAndEveryDocumentedKeyIsRead) {
  TempDir dir;
  const auto rows = DocumentedRows();
  ASSERT_GT(rows.size(), 80u);
  const auto parameters = PluginParameterNames();
  std::set<std::string> read;
  for (const Resolved& run : ReferenceRuns(dir)) {
    for (const Node& n : run.nodes) {
      read.insert(n.typed);
      read.insert(n.generic);
      if (n.leaf) {
        EXPECT_TRUE(rows.count(n.typed) || rows.count(n.generic))
            << "the code reads " << n.typed << " but docs/config.md has no row for it";
      }
    }
    for (const std::string& p : run.params) {
      EXPECT_TRUE(parameters.count(p))
          << "contact parameter '" << p << "' is not in the tables of plugins/*/README.md";
    }
  }
  for (const auto& [key, row] : rows) {
    EXPECT_TRUE(read.count(key)) << "docs/config.md documents " << key
                                 << ", which no reference run reads (configs/reference.yaml)";
  }
}

// Only the required keys, and an element of every kind of list, so that the code fills in
// every default.
constexpr const char* kMinimal = R"(
domain: {min: [-0.01, -0.01, -0.01], max: [0.11, 0.11, 0.3]}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs: [{materials: [soil, soil]}, {materials: [soil, steel]}]
particles:
  import: {file: spheres.csv}
  generate: {min: [0, 0, 0.05], max: [0.07, 0.07, 0.09]}
geometry:
  - {name: floor, point: [0, 0, 0]}
  - {name: bin, type: box, min: [0, 0, 0], max: [0.1, 0.1, 0.3]}
  - {name: roller, type: cylinder, position: [0.05, 0.05, 0.25], radius_m: 0.02,
     motion: {segments: [{}]}}
  - {name: probe, type: probe, position: [0.02, 0.02, 0.2]}
)";

TEST(ConfigReference, DocumentedDefaultsAreTheValuesTheCodeFillsIn) {
  TempDir dir;
  WriteText(dir.File("minimal.yaml"), kMinimal);
  WriteText(dir.File("spheres.csv"), "x_m,y_m,z_m,radius_m\n0.05,0.05,0.005,0.005\n");
  std::vector<Resolved> runs;
  for (const std::string& scale : {std::string("{}"), std::string("{distribution: fixed}")}) {
    runs.push_back(
        ResolvedConfigOf(RunOk({"minimal.yaml", "--set", "particles.generate.scale=" + scale}, dir,
                               dir.path(), dir.File("out/run.h5"))));
  }
  int checked = 0;
  for (const auto& [key, row] : DocumentedRows()) {
    if (!row.literal_default) continue;
    const YAML::Node expected = YAML::Load(*row.literal_default);
    // A key of list elements (geometry[].type) or one the second run sets (the scale) also
    // appears with given values; at least one occurrence must be the filled-in default.
    bool found = false;
    bool matches = false;
    std::string seen;
    for (const Resolved& run : runs) {
      for (const Node& n : run.nodes) {
        if (n.typed != key && n.generic != key) continue;
        found = true;
        matches = matches || SameValue(n.value, expected);
        seen.append(" ").append(YAML::Dump(n.value));
      }
    }
    EXPECT_TRUE(found) << key << ": the minimal configs of this test do not exercise its default";
    EXPECT_TRUE(!found || matches) << key << ": docs/config.md says the default is "
                                   << *row.literal_default << ", the code fills in" << seen;
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

}  // namespace
}  // namespace seedbed::scenario
