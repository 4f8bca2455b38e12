// Loading contact-model plugins (contact/plugin_loader.h): the example out-of-tree plugin
// (plugins/examples/walton_braun) and two libraries the loader must refuse, all built by
// tests/extra.cmake into SEEDBED_TEST_PLUGIN_DIR.
#include "seedbed/contact/plugin_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "seedbed/contact/interaction_table.h"
#include "tests/unit/contact/contact_fixture.h"

namespace seedbed::contact {
namespace {

const std::string kDir = SEEDBED_TEST_PLUGIN_DIR;
const std::string kExample = kDir + "/walton_braun.so";

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PluginLoader, LoadsTheExamplePluginAndItsModelWorks) {
  ModelRegistry registry = ModelRegistry::WithBuiltins();
  const LoadedPlugin loaded = LoadPlugin(kExample, registry);
  EXPECT_EQ(loaded.models, std::vector<std::string>{"walton_braun"});
  EXPECT_EQ(registry.Lookup("walton_braun").origin, "plugin " + loaded.path);
  // A second load of the same file is a no-op.
  EXPECT_TRUE(LoadPlugin(kExample, registry).models.empty());

  const std::string yaml = testing::ContactYaml(
      "- {materials: [soil, soil], model: walton_braun, params: {loading_stiffness: 1000, "
      "unloading_stiffness: 4000}}");
  const InteractionTable table =
      InteractionTable::FromConfig(Config::FromString(yaml, {}, "p.yaml"), registry);
  const ContactModel& m = table.Require(0, 0);
  EXPECT_EQ(m.Name(), "walton_braun");
  std::vector<double> h(static_cast<std::size_t>(m.HistorySize()));
  ContactResult r = testing::EvaluateOne(m, testing::SphereContact(1e-4, h.data()));
  EXPECT_DOUBLE_EQ(r.force.z(), 0.1);  // k1 d
  EXPECT_EQ(m.BranchNames()[r.branch], "loading");
  r = testing::EvaluateOne(m, testing::SphereContact(0.9e-4, h.data()));
  EXPECT_NEAR(r.force.z(), 4000 * (0.9e-4 - 1e-4 * 0.75), 1e-15);  // k2 (d - d0)
  EXPECT_EQ(m.BranchNames()[r.branch], "unloading");

  // The plugin's own validation reaches the user as seedbed::Error with the key path.
  const std::string bad = testing::ContactYaml(
      "- {materials: [soil, soil], model: walton_braun, params: {loading_stiffness: 1000, "
      "unloading_stiffness: 500}}");
  EXPECT_NE(ErrorOf([&] {
              InteractionTable::FromConfig(Config::FromString(bad, {}, "p.yaml"), registry);
            }).find("p.yaml: contact.pairs.0.params.unloading_stiffness = 500: must be >= 1000"),
            std::string::npos);
}

TEST(PluginLoader, LoadsPluginsListedInTheConfigRelativeToIt) {
  const std::string dir = ::testing::TempDir() + "seedbed_plugin_cfg";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/c.yaml";
  std::ofstream(path) << testing::kMaterials << "contact:\n  plugins: ["
                      << std::filesystem::relative(kExample, dir).string()
                      << "]\n  pairs:\n    - {materials: [soil, soil], model: walton_braun, "
                         "params: {loading_stiffness: 1000}}\n";
  const InteractionTable t = InteractionTable::FromConfig(Config::LoadFile(path));
  EXPECT_EQ(t.Require(0, 0).Name(), "walton_braun");
}

TEST(PluginLoader, RefusesAnotherApiVersionNamingBoth) {
  ModelRegistry registry;
  const std::string path = kDir + "/wrong_api_version.so";
  const std::string message = ErrorOf([&] { LoadPlugin(path, registry); });
  EXPECT_NE(
      message.find(StrCat("contact plugin '", path, "' was built for contact-model API version ",
                          kPluginApiVersion + 41, ", but this seedbed provides API version ",
                          kPluginApiVersion)),
      std::string::npos)
      << message;
  EXPECT_TRUE(registry.Names().empty());
}

TEST(PluginLoader, MissingFileOrEntryPointIsAClearError) {
  ModelRegistry registry;
  EXPECT_EQ(ErrorOf([&] { LoadPlugin(kDir + "/nope.so", registry); }),
            "contact plugin '" + kDir + "/nope.so': no such file");
  const std::string lib = kDir + "/no_entry_point.so";
  EXPECT_NE(ErrorOf([&] { LoadPlugin(lib, registry); })
                .find("contact plugin '" + lib +
                      "' is not a seedbed contact plugin: it does not "
                      "export seedbed_contact_plugin_api_version"),
            std::string::npos);
  // A file that is not a shared library: dlopen's reason is passed on.
  const std::string text = ::testing::TempDir() + "not_a_library.so";
  std::ofstream(text) << "hello\n";
  EXPECT_NE(ErrorOf([&] { LoadPlugin(text, registry); }).find("cannot be loaded: "),
            std::string::npos);
}

}  // namespace
}  // namespace seedbed::contact
