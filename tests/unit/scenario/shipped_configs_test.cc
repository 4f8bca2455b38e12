// The shipped scenario configs (configs/*.yaml): the default slice has the paper's bin length and
// depth and the measured active zone, and configs/slice_short.yaml and configs/full_bin.yaml are
// the same soil, roller and probes with only the bin's size changed (and the short slice without
// the zone, as its published results ran), so results on them compare with the default's.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

#include "seedbed/core/config.h"
#include "seedbed/scenario/active_zone.h"

namespace seedbed {
namespace {

std::string Shipped(const std::string& name) {
  return std::string(SEEDBED_SOURCE_DIR) + "/configs/" + name;
}

// Every leaf below `a` and `b` is equal, except the dotted paths in `except`; `path` names the
// first difference in the failure message.
void ExpectSameExcept(const YAML::Node& a, const YAML::Node& b, const std::string& path,
                      const std::set<std::string>& except) {
  if (except.count(path)) return;
  ASSERT_EQ(a.Type(), b.Type()) << path;
  if (a.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : a) keys.insert(kv.first.as<std::string>());
    for (const auto& kv : b) keys.insert(kv.first.as<std::string>());
    for (const std::string& k : keys) {
      const std::string sub = path.empty() ? k : path + "." + k;
      if (except.count(sub)) continue;
      ASSERT_TRUE(a[k] && b[k]) << sub << " is in one config only";
      ExpectSameExcept(a[k], b[k], sub, except);
    }
  } else if (a.IsSequence()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i)
      ExpectSameExcept(a[i], b[i], path + "." + std::to_string(i), except);
  } else if (a.IsScalar()) {
    EXPECT_EQ(a.as<std::string>(), b.as<std::string>()) << path;
  }
}

TEST(ShippedConfigs, TheDefaultSliceHasThePapersLengthAndDepth) {
  const Config slice = Config::LoadFile(Shipped("slice.yaml"));
  const Config bed = slice.Child("bed");
  EXPECT_DOUBLE_EQ(bed.Require<double>("length_m"), 3.0);
  EXPECT_DOUBLE_EQ(bed.Require<double>("depth_m"), 0.4);
  EXPECT_DOUBLE_EQ(bed.Require<double>("width_m"), 0.07);
  EXPECT_EQ(slice.Child("probes").Require<int>("count"), 4);
  // The zone docs/convergence.md measured ("The active zone").
  const scenario::ActiveZoneOptions zone = scenario::ActiveZoneOptions::FromConfig(slice);
  EXPECT_TRUE(zone.enabled);
  EXPECT_DOUBLE_EQ(zone.roller_behind, 0.5);
  EXPECT_DOUBLE_EQ(zone.roller_ahead, 0.8);
  EXPECT_DOUBLE_EQ(zone.probe_reach, 0.1);
}

TEST(ShippedConfigs, TheShortSliceDiffersFromTheDefaultOnlyInLength) {
  const Config slice = Config::LoadFile(Shipped("slice.yaml"));
  const Config short_slice = Config::LoadFile(Shipped("slice_short.yaml"));
  EXPECT_DOUBLE_EQ(short_slice.Child("bed").Require<double>("length_m"), 0.8);
  ExpectSameExcept(slice.Node(), short_slice.Node(), "", {"bed.length_m", "active_zone.enabled"});
  EXPECT_FALSE(scenario::ActiveZoneOptions::FromConfig(short_slice).enabled);
}

TEST(ShippedConfigs, TheFullBinDiffersFromTheDefaultOnlyInTheBinAndTheProbes) {
  const Config slice = Config::LoadFile(Shipped("slice.yaml"));
  const Config full = Config::LoadFile(Shipped("full_bin.yaml"));
  EXPECT_DOUBLE_EQ(full.Child("bed").Require<double>("length_m"), 3.0);
  EXPECT_DOUBLE_EQ(full.Child("bed").Require<double>("width_m"), 1.7);
  EXPECT_EQ(full.Child("probes").Require<int>("count"), 19);
  ExpectSameExcept(slice.Node(), full.Node(), "", {"bed.width_m", "bed.periodic", "probes.count"});
}

}  // namespace
}  // namespace seedbed
