#include "seedbed/core/config.h"

#include <gtest/gtest.h>

#include <cmath>

namespace seedbed {
namespace {

TEST(Config, ReadsValuesAndRecordsDefaults) {
  Config c = Config::FromString("roller:\n  speed_mps: 1.0\n");
  Config roller = c.Child("roller");
  EXPECT_DOUBLE_EQ(roller.Positive("speed_mps", 0.5), 1.0);
  EXPECT_DOUBLE_EQ(roller.Positive("radius_m", 0.115), 0.115);
  EXPECT_NE(c.Dump().find("radius_m: 0.115"), std::string::npos);
  EXPECT_NO_THROW(c.CheckAllUsed());
}

TEST(Config, UnknownKeyIsNamedWithSuggestion) {
  Config c = Config::FromString("roller:\n  sped_mps: 1.0\n", {}, "job.yaml");
  c.Child("roller").Get<double>("speed_mps", 1.0);
  try {
    c.CheckAllUsed();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("job.yaml: unknown key 'roller.sped_mps'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean 'roller.speed_mps'"), std::string::npos) << msg;
  }
}

TEST(Config, RejectsNaNAndBadTypesNamingTheKey) {
  Config c = Config::FromString("a: .nan\nb: hello\nc: -2\n", {}, "x.yaml");
  EXPECT_THROW(
      {
        try {
          c.Get<double>("a", 1.0);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("x.yaml: a = nan: must be a finite number"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      Error);
  EXPECT_THROW(c.Get<double>("b", 1.0), Error);
  try {
    c.Positive("c", 1.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c = -2: must be > 0"), std::string::npos) << e.what();
  }
}

TEST(Config, OverridesCreateAndReplaceValues) {
  Config c = Config::FromString("a:\n  b: 1\nlist: [{x: 1}, {x: 2}]\n",
                                {"a.b=3", "a.c.d=[1, 2]", "list.1.x=5"});
  EXPECT_EQ(c.Child("a").Get<int>("b", 0), 3);
  EXPECT_EQ(c.Child("a").Child("c").Get<std::vector<double>>("d", {}), (std::vector<double>{1, 2}));
  Config list = c.List("list");
  ASSERT_EQ(list.Size(), 2u);
  EXPECT_EQ(list.Element(1).Get<int>("x", 0), 5);
  EXPECT_THROW(Config::FromString("a: 1\n", {"novalue"}), Error);
  EXPECT_THROW(Config::FromString("a: 1\n", {"a.b=2"}), Error);
}

TEST(Config, SyntaxErrorNamesLine) {
  try {
    Config::FromString("a: 1\nb: [1, 2\n", {}, "bad.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: YAML syntax error at line"), std::string::npos)
        << e.what();
  }
}

TEST(Config, MissingFileIsAnError) {
  EXPECT_THROW(Config::LoadFile("/nonexistent/seedbed.yaml"), Error);
}

}  // namespace
}  // namespace seedbed
