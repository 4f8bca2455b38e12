// `include:` in config files (core/config.h): merge order, relative paths, nesting, cycles and
// messages that name the file a key came from.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "seedbed/core/config.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed {
namespace {

using io::testing::TempDir;

void Write(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigInclude, IncludingFileWinsAndMappingsMergeKeyByKey) {
  TempDir dir;
  Write(dir.File("material.yaml"),
        "materials:\n  soil: {density: 2600, shear_modulus: 1.0e6}\n"
        "contact:\n  pairs: [{materials: [soil, soil], friction: 0.5}]\n");
  Write(dir.File("run.yaml"),
        "include: material.yaml\nmaterials:\n  soil: {shear_modulus: 2.0e6}\nseed: 3\n");
  Config c = Config::LoadFile(dir.File("run.yaml"));
  Config soil = c.Child("materials").Child("soil");
  EXPECT_DOUBLE_EQ(soil.Require<double>("shear_modulus"), 2.0e6);  // the including file wins
  EXPECT_DOUBLE_EQ(soil.Require<double>("density"), 2600);         // merged from the include
  // Lists are not merged: the included pair arrives whole (both of its keys).
  Config pair = c.Child("contact").List("pairs").Element(0);
  EXPECT_DOUBLE_EQ(pair.Require<double>("friction"), 0.5);
  EXPECT_EQ(pair.Require<std::vector<std::string>>("materials"),
            (std::vector<std::string>{"soil", "soil"}));
  EXPECT_EQ(c.Require<int>("seed"), 3);
  EXPECT_FALSE(c.Has("include"));
  EXPECT_EQ(c.Dump().find("include"), std::string::npos);
  ASSERT_EQ(c.IncludedFiles().size(), 1u);
  EXPECT_NE(c.IncludedFiles()[0].find("material.yaml"), std::string::npos);
  EXPECT_NO_THROW(c.CheckAllUsed());
}

TEST(ConfigInclude, LaterIncludesWinOverEarlierAndListsReplaceWhole) {
  TempDir dir;
  Write(dir.File("base.yaml"),
        "bed: {length_m: 0.5, width_m: 0.07}\n"
        "contact:\n  pairs: [{materials: [soil, soil]}, {materials: [soil, steel]}]\n");
  Write(dir.File("calib.yaml"), "bed: {width_m: 0.05}\ncontact:\n  pairs: [{materials: [a, a]}]\n");
  Write(dir.File("run.yaml"), "include: [base.yaml, calib.yaml]\n");
  Config c = Config::LoadFile(dir.File("run.yaml"));
  EXPECT_DOUBLE_EQ(c.Child("bed").Require<double>("length_m"), 0.5);
  EXPECT_DOUBLE_EQ(c.Child("bed").Require<double>("width_m"), 0.05);
  EXPECT_EQ(c.Child("contact").List("pairs").Size(), 1u);
}

TEST(ConfigInclude, PathsAreRelativeToTheIncludingFileAndNest) {
  TempDir dir;
  Write(dir.File("soils/loam/material.yaml"), "include: ../common.yaml\nseed: 2\n");
  Write(dir.File("soils/common.yaml"), "seed: 1\ngravity: [0, 0, -9.81]\n");
  Write(dir.File("runs/run.yaml"), "include: [../soils/loam/material.yaml]\n");
  Config c = Config::LoadFile(dir.File("runs/run.yaml"));
  EXPECT_EQ(c.Require<int>("seed"), 2);
  EXPECT_EQ(c.Require<std::vector<double>>("gravity").size(), 3u);
  EXPECT_EQ(c.IncludedFiles().size(), 2u);
}

TEST(ConfigInclude, OverridesApplyAfterTheMerge) {
  TempDir dir;
  Write(dir.File("material.yaml"), "materials:\n  soil: {shear_modulus: 1.0e6}\n");
  Write(dir.File("run.yaml"), "include: material.yaml\n");
  Config c = Config::LoadFile(dir.File("run.yaml"), {"materials.soil.shear_modulus=3.0e6"});
  EXPECT_DOUBLE_EQ(c.Child("materials").Child("soil").Require<double>("shear_modulus"), 3.0e6);
  EXPECT_NE(ErrorOf([&] {
              Config::LoadFile(dir.File("run.yaml"), {"include=[x.yaml]"});
            }).find("includes are read from config files"),
            std::string::npos);
}

TEST(ConfigInclude, MessagesNameTheFileTheKeyCameFrom) {
  TempDir dir;
  Write(dir.File("material.yaml"), "materials:\n  soil: {shear_modulus: -1, densty: 2600}\n");
  Write(dir.File("run.yaml"), "include: material.yaml\nbed: {length_m: 0.5}\n");
  Config c = Config::LoadFile(dir.File("run.yaml"));
  Config soil = c.Child("materials").Child("soil");
  const std::string bad = ErrorOf([&] { soil.Positive("shear_modulus", 1e6); });
  EXPECT_NE(bad.find("material.yaml: materials.soil.shear_modulus = -1: must be > 0"),
            std::string::npos)
      << bad;
  c.Child("bed").Require<double>("length_m");
  const std::string unknown = ErrorOf([&] { c.CheckAllUsed(); });
  EXPECT_NE(unknown.find("material.yaml: unknown key 'materials.soil.densty'"), std::string::npos)
      << unknown;
  // A key of the including file is reported with the including file.
  const std::string own = ErrorOf([&] { c.Child("bed").Positive("width_m", -2); });
  EXPECT_NE(own.find("run.yaml: bed.width_m"), std::string::npos) << own;
  EXPECT_EQ(c.OriginOf("bed"), dir.File("run.yaml"));
}

TEST(ConfigInclude, BadIncludesAreErrorsNamingTheIncludingFile) {
  TempDir dir;
  Write(dir.File("missing.yaml"), "include: nowhere.yaml\n");
  EXPECT_NE(ErrorOf([&] {
              Config::LoadFile(dir.File("missing.yaml"));
            }).find("missing.yaml: include: cannot open 'nowhere.yaml'"),
            std::string::npos);
  Write(dir.File("a.yaml"), "include: b.yaml\n");
  Write(dir.File("b.yaml"), "include: a.yaml\n");
  EXPECT_NE(ErrorOf([&] { Config::LoadFile(dir.File("a.yaml")); }).find("include cycle"),
            std::string::npos);
  Write(dir.File("self.yaml"), "include: self.yaml\n");
  EXPECT_NE(ErrorOf([&] { Config::LoadFile(dir.File("self.yaml")); }).find("include cycle"),
            std::string::npos);
  Write(dir.File("syntax.yaml"), "a: [1, 2\n");
  Write(dir.File("top.yaml"), "include: syntax.yaml\n");
  EXPECT_NE(ErrorOf([&] {
              Config::LoadFile(dir.File("top.yaml"));
            }).find("syntax.yaml: YAML syntax error at line"),
            std::string::npos);
  Write(dir.File("list.yaml"), "- 1\n- 2\n");
  Write(dir.File("top2.yaml"), "include: [list.yaml]\n");
  EXPECT_NE(ErrorOf([&] {
              Config::LoadFile(dir.File("top2.yaml"));
            }).find("list.yaml: the document must be a mapping"),
            std::string::npos);
  Write(dir.File("top3.yaml"), "include: {a: 1}\n");
  EXPECT_NE(ErrorOf([&] {
              Config::LoadFile(dir.File("top3.yaml"));
            }).find("top3.yaml: include: must be a file name or a list of file names"),
            std::string::npos);
}

TEST(ConfigInclude, TheSameFileTwiceIsNotACycle) {
  TempDir dir;
  Write(dir.File("common.yaml"), "seed: 5\n");
  Write(dir.File("a.yaml"), "include: common.yaml\nbed: {length_m: 1}\n");
  Write(dir.File("top.yaml"), "include: [common.yaml, a.yaml]\n");
  Config c = Config::LoadFile(dir.File("top.yaml"));
  EXPECT_EQ(c.Require<int>("seed"), 5);
}

TEST(ConfigInclude, WithoutIncludesNothingChanges) {
  Config c = Config::FromString("a: {b: 1}\n", {}, "plain.yaml");
  EXPECT_TRUE(c.IncludedFiles().empty());
  EXPECT_EQ(c.OriginOf("a"), "plain.yaml");
  EXPECT_EQ(c.Child("a").Require<int>("b"), 1);
}

}  // namespace
}  // namespace seedbed
