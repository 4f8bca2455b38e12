// InteractionTable, ModelRegistry and the host ParamReader (contact/interaction_table.h,
// registry.h, config_params.h).
#include "seedbed/contact/interaction_table.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "seedbed/contact/registry.h"
#include "tests/unit/contact/contact_fixture.h"

namespace seedbed::contact {
namespace {

using testing::ContactYaml;
using testing::Table;

void ExpectError(const std::function<void()>& f, const std::string& message) {
  try {
    f();
    FAIL() << "no error; expected: " << message;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(InteractionTable, ReadsMaterialsAndPairsUnordered) {
  const InteractionTable t = Table(
      "- {materials: [soil, soil], model: eepa}\n"
      "- {materials: [steel, soil], model: hertz_mindlin, restitution: 0.45}");
  ASSERT_EQ(t.MaterialCount(), 2);
  EXPECT_EQ(t.MaterialIndex("steel"), 1);
  const Material& soil = t.GetMaterial(t.MaterialIndex("soil"));
  EXPECT_DOUBLE_EQ(soil.youngs_modulus, 2 * 1.0e6 * 1.28);  // from the shear modulus
  EXPECT_DOUBLE_EQ(soil.ShearModulus(), 1.0e6);
  EXPECT_DOUBLE_EQ(t.GetMaterial(1).youngs_modulus, 2.0e11);
  EXPECT_EQ(t.Require(0, 0).Name(), "eepa");
  EXPECT_EQ(t.Model(0, 1), t.Model(1, 0));
  EXPECT_EQ(t.Require(1, 0).Name(), "hertz_mindlin");
  EXPECT_EQ(t.Model(1, 1), nullptr);
  EXPECT_DOUBLE_EQ(t.Coefficients(0, 1).restitution, 0.45);
  // Dense, unordered pair indices.
  EXPECT_EQ(t.PairCount(), 3);
  EXPECT_EQ(InteractionTable::PairIndex(0, 0), 0);
  EXPECT_EQ(InteractionTable::PairIndex(1, 0), 1);
  EXPECT_EQ(InteractionTable::PairIndex(0, 1), 1);
  EXPECT_EQ(InteractionTable::PairIndex(1, 1), 2);
  EXPECT_EQ(t.ModelAt(1), t.Model(0, 1));
}

TEST(InteractionTable, MissingPairIsNamedWhenRequired) {
  const InteractionTable t = Table("- {materials: [soil, soil]}");
  ExpectError([&] { t.Require(0, 1); },
              "no contact model for materials (soil, steel): add an entry to contact.pairs with "
              "materials: [soil, steel]");
  ExpectError([&] { t.MaterialIndex("clay"); }, "unknown material 'clay' (known: soil, steel)");
}

TEST(InteractionTable, DefaultsAreThePapersValuesAndAreWrittenIntoTheConfig) {
  const Config c = Config::FromString(ContactYaml("- {materials: [soil, soil]}"), {}, "t.yaml");
  const InteractionTable t = InteractionTable::FromConfig(c);
  EXPECT_EQ(t.Require(0, 0).Name(), "eepa");
  const PairCoefficients& k = t.Coefficients(0, 0);
  EXPECT_DOUBLE_EQ(k.restitution, 0.55);
  EXPECT_DOUBLE_EQ(k.friction, 0.33);
  EXPECT_DOUBLE_EQ(k.rolling_friction, 0.15);
  // The resolved config (what every output file stores) holds every default.
  const Config resolved = Config::FromString(c.Dump());
  const Config pair = resolved.Child("contact").List("pairs").Element(0);
  EXPECT_DOUBLE_EQ(pair.Require<double>("restitution"), 0.55);
  const Config params = pair.Child("params");
  EXPECT_EQ(params.Require<std::string>("normal"), "eepa");
  EXPECT_EQ(params.Require<std::string>("adhesion"), "surface_energy");
  EXPECT_DOUBLE_EQ(params.Require<double>("surface_energy"), 30);
  EXPECT_DOUBLE_EQ(params.Require<double>("plasticity_ratio"), 0.7);
  EXPECT_DOUBLE_EQ(params.Require<double>("slope_exponent"), 1.5);
  EXPECT_DOUBLE_EQ(params.Require<double>("adhesion_exponent"), 5);
  EXPECT_DOUBLE_EQ(params.Require<double>("pull_off_force"), 0);
  EXPECT_DOUBLE_EQ(params.Require<double>("tangential_stiffness_multiplier"), 0.2857);
  EXPECT_NO_THROW(c.CheckAllUsed());
  // contact.defaults override the paper's values for pairs that do not set their own.
  const InteractionTable d = InteractionTable::FromConfig(Config::FromString(
      std::string(testing::kMaterials) +
      "contact:\n  defaults: {model: hertz_mindlin, friction: 0.5}\n"
      "  pairs: [{materials: [soil, steel]}, {materials: [soil, soil], friction: 0.2}]\n"));
  EXPECT_EQ(d.Require(0, 1).Name(), "hertz_mindlin");
  EXPECT_DOUBLE_EQ(d.Coefficients(0, 1).friction, 0.5);
  EXPECT_DOUBLE_EQ(d.Coefficients(0, 0).friction, 0.2);
}

TEST(InteractionTable, BadInputNamesTheKey) {
  ExpectError([] { Table("- {materials: [soil, clay]}"); },
              "test.yaml: contact.pairs.0.materials.1 = clay: unknown material (known: soil, "
              "steel)");
  ExpectError([] { Table("- {materials: [soil]}"); },
              "test.yaml: contact.pairs.0.materials: must list two materials, got 1");
  ExpectError([] { Table("- {materials: [soil, steel]}\n- {materials: [steel, soil]}"); },
              "test.yaml: contact.pairs.1: materials (steel, soil) already have a contact model "
              "(contact.pairs.0)");
  ExpectError([] { Table("- {materials: [soil, soil], model: jkr}"); },
              "test.yaml: contact.pairs.0.model = jkr: unknown contact model (known: eepa, "
              "hertz_mindlin, linear)");
  ExpectError([] { Table("- {materials: [soil, soil], rolling_friction: .nan}"); },
              "contact.pairs.0.rolling_friction = nan: must be a finite number");
  ExpectError(
      [] {
        InteractionTable::FromConfig(Config::FromString(
            "materials:\n  soil: {density: 2600, youngs_modulus: 1e6, shear_modulus: 1e6, "
            "poisson_ratio: 0.3}\ncontact: {pairs: []}\n",
            {}, "m.yaml"));
      },
      "m.yaml: materials.soil: give exactly one of youngs_modulus and shear_modulus (both are "
      "set)");
  ExpectError(
      [] {
        InteractionTable::FromConfig(Config::FromString(
            "materials:\n  soil: {density: 2600, youngs_modulus: 1e6, poisson_ratio: 0.7}\n"
            "contact: {pairs: []}\n",
            {}, "m.yaml"));
      },
      "m.yaml: materials.soil.poisson_ratio = 0.7: must be in (-1, 0.5]");
  ExpectError(
      [] {
        InteractionTable::FromConfig(Config::FromString(
            "materials:\n  soil: {youngs_modulus: 1e6, poisson_ratio: 0.3}\ncontact: {pairs: []}\n",
            {}, "m.yaml"));
      },
      "m.yaml: materials.soil.density: missing (required)");
}

TEST(ModelRegistry, ListsTheBuiltinsAndRefusesDuplicatesAndUnknownNames) {
  ModelRegistry r = ModelRegistry::WithBuiltins();
  EXPECT_EQ(r.Names(), (std::vector<std::string>{"eepa", "hertz_mindlin", "linear"}));
  EXPECT_EQ(r.Lookup("eepa").origin, "built-in");
  ExpectError([&] { r.Lookup("dmt"); },
              "unknown contact model 'dmt' (known: eepa, hertz_mindlin, linear)");
  ExpectError([&] { r.Add("linear", "again", r.Lookup("eepa").factory); },
              "contact model 'linear' is registered twice: by built-in and by built-in");
  ExpectError([&] { r.Add("", "no name", r.Lookup("eepa").factory); }, "has an empty name");
  ExpectError([&] { r.Add("x", "no factory", nullptr); },
              "contact model 'x' (built-in) has no factory");
}

}  // namespace
}  // namespace seedbed::contact
