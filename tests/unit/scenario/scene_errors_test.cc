// Bad input through Scene::FromConfig (scenario/scene.h): every error stops before the first step
// (or at it, for what only the neighbour list can see) with a message that names the offending
// key, file line or item. Each test also shows that the corrected input is accepted, so the
// error is caused by the bad item and nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/io/checkpoint.h"
#include "seedbed/io/h5.h"
#include "seedbed/scenario/scene.h"
#include "tests/fixtures/run_seedbed.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::scenario {
namespace {

using io::testing::TempDir;
using seedbed::testing::WriteText;

// A 0.10 x 0.08 m slice, periodic in y, with floor and end walls; particles come from the tests.
constexpr const char* kBase = R"(
seed: 1
domain: {min: [0, 0, -0.01], max: [0.1, 0.08, 0.2], periodic: y}
time_step: {dt: 5.0e-5}
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - {materials: [soil, soil], model: linear, params: {normal_stiffness: 1000}}
    - {materials: [soil, steel], model: linear, params: {normal_stiffness: 1000}}
geometry:
  - {name: bin, type: box, min: [0, 0, 0], max: [0.1, 0.08, 0.2], material: steel}
)";

std::unique_ptr<Scene> Build(const std::vector<std::string>& overrides,
                             const std::string& yaml = kBase) {
  return Scene::FromConfig(Config::FromString(yaml, overrides));
}

// The message of the seedbed::Error that `f` throws (a test failure if it throws none).
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no seedbed::Error thrown";
  return "";
}

std::string BuildError(const std::vector<std::string>& overrides, const std::string& yaml = kBase) {
  return ErrorOf([&] { Build(overrides, yaml); });
}

std::string Import(const std::string& file, const std::string& format = "spheres") {
  return "particles={import: {file: " + file + ", format: " + format + "}}";
}

// Two soil spheres (r = 5 and 3 mm) resting on the floor.
std::string TwoSpheres(const TempDir& dir) {
  const std::string path = dir.File("two.csv");
  WriteText(path, "x_m,y_m,z_m,radius_m\n0.03,0.04,0.005,0.005\n0.07,0.04,0.003,0.003\n");
  return path;
}

TEST(SceneErrors, UnknownKeyNamesItsPathAndTheNearestKnownKey) {
  TempDir dir;
  const std::string spheres = Import(TwoSpheres(dir));
  // Unknown keys are found once every section has been read (Config::CheckAllUsed).
  const Config ok = Config::FromString(kBase, {spheres});
  Scene::FromConfig(ok);
  EXPECT_NO_THROW(ok.CheckAllUsed());

  const Config typo = Config::FromString(kBase, {spheres, "collision.skn=0.001"});
  ASSERT_NO_THROW(Scene::FromConfig(typo));
  EXPECT_EQ(ErrorOf([&] { typo.CheckAllUsed(); }),
            "<string>: unknown key 'collision.skn' (did you mean 'collision.skin'?)");

  const Config in_list = Config::FromString(kBase, {spheres, "geometry.0.face=[x-]"});
  Scene::FromConfig(in_list);
  EXPECT_EQ(ErrorOf([&] { in_list.CheckAllUsed(); }),
            "<string>: unknown key 'geometry.0.face' (did you mean 'geometry.0.faces'?)");

  const Config far = Config::FromString(kBase, {spheres, "banana=1"});
  Scene::FromConfig(far);
  EXPECT_EQ(ErrorOf([&] { far.CheckAllUsed(); }), "<string>: unknown key 'banana'");
}

TEST(SceneErrors, NegativeRadiusInAnImportedCsvNamesFileAndLine) {
  TempDir dir;
  const std::string bad = dir.File("bed.csv");
  WriteText(bad,
            "# two spheres\n"
            "x_m,y_m,z_m,radius_m\n"
            "0.03,0.04,0.005,0.005\n"
            "0.07,0.04,0.005,-0.004\n");
  EXPECT_EQ(BuildError({Import(bad)}), bad + ":4: radius_m = -0.004: must be > 0");

  const std::string zero = dir.File("zero.csv");
  WriteText(zero, "x_m,y_m,z_m,radius_m\n0.03,0.04,0.005,0\n");
  EXPECT_EQ(BuildError({Import(zero)}), zero + ":2: radius_m = 0: must be > 0");

  const std::string clumps = dir.File("clumps.csv");
  WriteText(clumps,
            "x_m,y_m,z_m,qw,qx,qy,qz,template,scale\n"
            "0.05,0.04,0.02,1,0,0,0,round,1.0\n"
            "0.05,0.04,0.05,1,0,0,0,round,-1\n");
  EXPECT_EQ(BuildError({Import(clumps, "clumps")}), clumps + ":3: scale = -1: must be > 0");

  EXPECT_EQ(Build({Import(TwoSpheres(dir))})->world().store().NumClumps(), 2u);
}

TEST(SceneErrors, NaNInAConfigValueOrCsvNamesTheKey) {
  TempDir dir;
  const std::string spheres = Import(TwoSpheres(dir));
  EXPECT_EQ(BuildError({spheres, "gravity=[0, 0, .nan]"}),
            "<string>: gravity = nan: must be a finite number");
  EXPECT_EQ(BuildError({spheres, "time_step.dt=.nan"}),
            "<string>: time_step.dt = nan: must be a finite number");
  EXPECT_EQ(BuildError({spheres, "materials.soil.density=.nan"}),
            "<string>: materials.soil.density = nan: must be a finite number");
  EXPECT_EQ(BuildError({spheres, "contact.pairs.0.params.normal_stiffness=.nan"}),
            "<string>: contact.pairs.0.params.normal_stiffness = nan: must be a finite number");
  EXPECT_EQ(BuildError({spheres, "domain.max=[0.1, .inf, 0.2]"}),
            "<string>: domain.max = inf: must be a finite number");

  const std::string nan_csv = dir.File("nan.csv");
  WriteText(nan_csv, "x_m,y_m,z_m,radius_m\n0.03,0.04,nan,0.005\n");
  EXPECT_EQ(BuildError({Import(nan_csv)}),
            nan_csv + ":2: column 'z_m': 'nan' is not a finite number");
  EXPECT_NO_THROW(Build({spheres}));
}

TEST(SceneErrors, TimeStepAboveTheStableLimitNamesTheRayleighTimeAndTheSmallestSphere) {
  TempDir dir;
  const std::string spheres = Import(TwoSpheres(dir));
  const auto table = contact::InteractionTable::FromConfig(Config::FromString(kBase));
  const double rayleigh = RayleighTime(table.GetMaterial(table.MaterialIndex("soil")), 0.003);
  const std::string names_rayleigh =
      StrCat("the Rayleigh time ", rayleigh, " s of the smallest sphere, r = 3 mm of 'soil'");

  // Soft springs: the Rayleigh time of the 3 mm sphere is the binding limit.
  const std::string soft = "contact.pairs.0.params.normal_stiffness=10";
  const std::string soft_walls = "contact.pairs.1.params.normal_stiffness=10";
  std::string e = BuildError({spheres, soft, soft_walls, StrCat("time_step.dt=", 1.2 * rayleigh)});
  EXPECT_NE(e.find(StrCat("<string>: time_step.dt = ", 1.2 * rayleigh,
                          " s is above the stable limit ", rayleigh, " s")),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(names_rayleigh), std::string::npos) << e;

  // The default springs: 1/10 of the contact time binds; the message still names both limits.
  e = BuildError({spheres, "time_step.dt=2e-4"});
  EXPECT_NE(e.find("<string>: time_step.dt = 0.0002 s is above the stable limit"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(names_rayleigh), std::string::npos) << e;
  EXPECT_NE(e.find("1/10 of the contact time"), std::string::npos) << e;
  EXPECT_NE(e.find("of soil-soil"), std::string::npos) << e;

  // Just below the limit the step is taken, and the report names the same sphere.
  const double below = std::stod(StrCat(0.9 * rayleigh));  // as the config text holds it
  const auto scene = Build({spheres, soft, soft_walls, StrCat("time_step.dt=", below)});
  EXPECT_EQ(scene->world().dt(), below);
  EXPECT_EQ(scene->time_step().rayleigh_material, "soil");
  EXPECT_EQ(scene->time_step().rayleigh_radius, 0.003);
  EXPECT_DOUBLE_EQ(scene->time_step().rayleigh_time, rayleigh);
}

TEST(SceneErrors, UnreadableOrTruncatedCheckpointNamesTheFile) {
  TempDir dir;
  const std::string spheres = Import(TwoSpheres(dir));
  const std::string path = dir.File("run.checkpoint.h5");
  {
    auto scene = Build({spheres});
    scene->world().Run(10);
    io::WriteCheckpoint(path, scene->world(), {scene->config().Dump(), 1, "run"});
  }
  auto load = [&](const std::string& file) {
    auto fresh = Scene::FromConfig(Config::FromString(kBase, {spheres}), Scene::Particles::kNone);
    io::ReadCheckpoint(file, fresh->world());
    return fresh->world().store().NumClumps();
  };
  EXPECT_EQ(load(path), 2u);

  const std::string truncated = dir.File("truncated.h5");
  std::filesystem::copy_file(path, truncated);
  std::filesystem::resize_file(truncated, std::filesystem::file_size(path) / 2);
  const std::string e = ErrorOf([&] { load(truncated); });
  EXPECT_EQ(e.rfind(truncated + ": not an HDF5 file or truncated", 0), 0u) << e;

  const std::string text = dir.File("text.h5");
  WriteText(text, "not hdf5\n");
  EXPECT_EQ(ErrorOf([&] { load(text); }), text + ": not an HDF5 file or truncated");

  const std::string other = dir.File("other.h5");
  io::H5File::Create(other).CreateGroup("clumps");
  EXPECT_EQ(ErrorOf([&] { load(other); }), other + ": not a seedbed checkpoint");

  EXPECT_EQ(ErrorOf([&] { load(dir.File("missing.h5")); }),
            dir.File("missing.h5") + ": no such file");
}

TEST(SceneErrors, UnknownMaterialModelOrTemplateNameIsNamedWithTheKnownOnes) {
  TempDir dir;
  const std::string spheres = Import(TwoSpheres(dir));
  EXPECT_EQ(BuildError({spheres, "contact.pairs.0.model=eepaa"}),
            "<string>: contact.pairs.0.model = eepaa: unknown contact model (known: eepa, "
            "hertz_mindlin, linear)");
  EXPECT_EQ(BuildError({spheres, "contact.pairs.1.materials=[soil, stel]"}),
            "<string>: contact.pairs.1.materials.1 = stel: unknown material (known: soil, steel)");
  EXPECT_EQ(BuildError({spheres, "particles.material=sand"}),
            "unknown material 'sand' (known: soil, steel)");
  EXPECT_EQ(BuildError({spheres, "geometry.0.material=iron"}),
            "unknown material 'iron' (known: soil, steel)");
  EXPECT_EQ(BuildError({"particles={import: {file: " + TwoSpheres(dir) + ", material: clay}}"}),
            "unknown material 'clay' (known: soil, steel)");

  const std::string clumps = dir.File("clumps.csv");
  WriteText(clumps, "x_m,y_m,z_m,qw,qx,qy,qz,template,scale\n0.05,0.04,0.02,1,0,0,0,clod,1\n");
  EXPECT_EQ(BuildError({Import(clumps, "clumps")}),
            "unknown clump template 'clod' (known: round, elongated, bent, flat, compact)");
  EXPECT_EQ(BuildError({"particles={generate: {min: [0, 0, 0.01], max: [0.1, 0.08, 0.1], "
                        "templates: [round, pebble]}}"}),
            "unknown clump template 'pebble' (known: round, elongated, bent, flat, compact)");
}

TEST(SceneErrors, PeriodicSliceTooNarrowForTheClumpsStopsAtTheFirstStep) {
  const std::string clumps =
      "particles={generate: {min: [0, 0, 0.01], max: [0.1, 0.1, 0.1], count: 3, "
      "templates: [elongated], scale: {distribution: fixed, value: 1.5}}}";
  auto narrow = Build({clumps, "domain.max=[0.1, 0.05, 0.2]"});
  const std::string e = ErrorOf([&] { narrow->world().Step(); });
  EXPECT_NE(e.find("periodic length 0.05 m along"), std::string::npos) << e;
  EXPECT_NE(e.find("is too short for these clumps: it must exceed"), std::string::npos) << e;
  EXPECT_EQ(narrow->world().step(), 0);

  auto wide = Build({clumps, "domain.max=[0.1, 0.1, 0.2]", "geometry.0.max=[0.1, 0.1, 0.2]"});
  EXPECT_NO_THROW(wide->world().Step());
}

TEST(SceneErrors, GeometryMaterialWithoutAContactPairNamesBothMaterials) {
  TempDir dir;
  const std::string spheres = Import(TwoSpheres(dir));
  const std::string rubber =
      "materials.rubber={density: 1100, youngs_modulus: 1.0e7, "
      "poisson_ratio: 0.45}";
  EXPECT_EQ(BuildError({spheres, rubber, "geometry.0.material=rubber"}),
            "no contact law for materials 'soil' and 'rubber', which meet in this scene (add a "
            "contact.pairs entry)");
  EXPECT_EQ(
      BuildError({"particles={import: {file: " + TwoSpheres(dir) + ", material: rubber}}", rubber}),
      "no contact law for materials 'rubber' and 'steel', which meet in this scene (add a "
      "contact.pairs entry)");
  // A material that nothing in the scene is made of needs no contact law.
  EXPECT_NO_THROW(Build({spheres, rubber}));
}

TEST(SceneErrors, MissingOrContradictoryKeysAreNamed) {
  TempDir dir;
  const std::string spheres = Import(TwoSpheres(dir));
  EXPECT_EQ(BuildError({spheres, "domain={max: [0.1, 0.08, 0.2]}"}),
            "<string>: domain.min: missing (required)");
  EXPECT_EQ(
      BuildError({spheres, "time_step={dt: 5.0e-5, rayleigh_fraction: 0.2}"}),
      "<string>: time_step: give either dt or rayleigh_fraction / steps_per_contact, not both");
  EXPECT_EQ(BuildError({spheres, "domain.periodic=w"}),
            "<string>: domain.periodic = 'w': must be x, y, z or none");
  EXPECT_EQ(BuildError({spheres, "geometry.0.faces=[x-, y+]"}),
            "<string>: geometry.0.faces: no wall along the periodic axis");
  EXPECT_EQ(BuildError({spheres,
                        "geometry=[{name: bin, type: box, min: [0, 0, 0], max: [0.1, 0.08, 0.2]}, "
                        "{name: bin/x-, type: plane, point: [0, 0, 0]}]"}),
            "geometry 'bin/x-' is defined twice");
  const std::string e =
      BuildError({"particles={generate: {min: [0, 0, 0.01], max: [0.1, 0.08, 0.1], count: 50}}"});
  EXPECT_EQ(e.rfind("<string>: particles.generate.count = 50: the region holds only ", 0), 0u) << e;
  EXPECT_EQ(BuildError({spheres, "collision.broadphase=sap"}),
            "<string>: collision.broadphase = 'sap': must be one of sweep_and_prune, "
            "dynamic_tree");
}

}  // namespace
}  // namespace seedbed::scenario
