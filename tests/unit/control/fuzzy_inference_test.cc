#include "experiments/control/fuzzy_inference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"

namespace seedbed::experiments {
namespace {

// SPEC section 5, typed in from the specification (rows e NB..PB, columns ec NB..PB).
const char* const kSpecTable[7] = {
    "PB PB PM PM PS PS ZO", "PB PM PM PM PS ZO ZO", "PM PM PM ZO ZO NM NM", "PM PM PS ZO NS NM NM",
    "PS PS ZO ZO NS NM NM", "ZO ZO NS NM NM NM NB", "ZO NS NS NM NM NB NB"};

Config SpecTableConfig() {
  std::string yaml = "rules:\n";
  for (const char* row : kSpecTable) yaml += std::string("  - \"") + row + "\"\n";
  return Config::FromString(yaml, {}, "spec.yaml");
}

TEST(FuzzyInference, PaperTableIsTheSpecTable) {
  const Config c = SpecTableConfig();
  EXPECT_EQ(ParseRuleTable(c.List("rules")), PaperRuleTable());
  const auto rows = FormatRuleTable(PaperRuleTable());
  for (int i = 0; i < 7; ++i) EXPECT_EQ(rows[static_cast<std::size_t>(i)], kSpecTable[i]);
}

TEST(FuzzyInference, EveryRuleCellFiresAloneAtItsPeaks) {
  const FuzzyInference fuzzy(PaperRuleTable());
  const RuleTable rules = PaperRuleTable();
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      const auto r = fuzzy.Evaluate(i - 3.0, j - 3.0);
      const Label expected = rules[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      EXPECT_DOUBLE_EQ(r.value, LabelCentre(expected)) << "cell e=" << i << " ec=" << j;
      EXPECT_EQ(r.label, expected) << "cell e=" << i << " ec=" << j;
      EXPECT_DOUBLE_EQ(r.strength_sum, 1.0);
    }
  }
}

TEST(FuzzyInference, WeightedAverageOfFourCellsWithMinAnd) {
  // e = -2.25 (NB 0.25, NM 0.75), ec = 0.4 (ZO 0.6, PS 0.4). Cells: (NB,ZO)=PM, (NB,PS)=PS,
  // (NM,ZO)=PM, (NM,PS)=PS. Strengths min(): 0.25, 0.25, 0.6, 0.4.
  const FuzzyInference fuzzy(PaperRuleTable());
  const auto r = fuzzy.Evaluate(-2.25, 0.4);
  const double expected = (0.25 * 2 + 0.25 * 1 + 0.6 * 2 + 0.4 * 1) / (0.25 + 0.25 + 0.6 + 0.4);
  EXPECT_NEAR(r.value, expected, 1e-15);
  EXPECT_NEAR(r.strength_sum, 1.5, 1e-15);
  EXPECT_EQ(r.label, Label::kPM);  // 1.5667 is nearest to 2
}

TEST(FuzzyInference, MembershipsArePartitionsWithShoulders) {
  for (double x = -6; x <= 6; x += 0.01) {
    const auto mu = Memberships(x);
    double sum = 0;
    int nonzero = 0;
    for (double m : mu) {
      EXPECT_GE(m, 0.0);
      sum += m;
      nonzero += m > 0;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << x;
    EXPECT_LE(nonzero, 2) << x;
  }
  EXPECT_DOUBLE_EQ(Memberships(-3)[0], 1.0);
  EXPECT_DOUBLE_EQ(Memberships(-100)[0], 1.0);
  EXPECT_DOUBLE_EQ(Memberships(3)[6], 1.0);
  EXPECT_DOUBLE_EQ(Memberships(42)[6], 1.0);
  EXPECT_DOUBLE_EQ(Memberships(0.5)[3], 0.5);
  EXPECT_DOUBLE_EQ(Memberships(0.5)[4], 0.5);
}

TEST(FuzzyInference, SaturatesBeyondTheUniverses) {
  const FuzzyInference fuzzy(PaperRuleTable());
  for (double e : {-3.0, -1.7, 0.0, 0.3, 2.5, 3.0}) {
    for (double big : {3.0, 3.5, 10.0, 1e6}) {
      EXPECT_DOUBLE_EQ(fuzzy.Evaluate(e, big).value, fuzzy.Evaluate(e, 3.0).value);
      EXPECT_DOUBLE_EQ(fuzzy.Evaluate(e, -big).value, fuzzy.Evaluate(e, -3.0).value);
      EXPECT_DOUBLE_EQ(fuzzy.Evaluate(big, e).value, fuzzy.Evaluate(3.0, e).value);
      EXPECT_DOUBLE_EQ(fuzzy.Evaluate(-big, e).value, fuzzy.Evaluate(-3.0, e).value);
    }
  }
  // Far beyond both corners: the corner cells alone.
  EXPECT_DOUBLE_EQ(fuzzy.Evaluate(-50, -50).value, 3.0);  // NB, NB -> PB
  EXPECT_DOUBLE_EQ(fuzzy.Evaluate(50, 50).value, -3.0);   // PB, PB -> NB
  EXPECT_DOUBLE_EQ(fuzzy.Evaluate(-50, 50).value, 0.0);   // NB, PB -> ZO
}

TEST(FuzzyInference, LabelIsTheNearestOutputSetTiesTowardsZero) {
  EXPECT_EQ(LabelOf(0.0), Label::kZO);
  EXPECT_EQ(LabelOf(0.5), Label::kZO);
  EXPECT_EQ(LabelOf(-0.5), Label::kZO);
  EXPECT_EQ(LabelOf(0.5000001), Label::kPS);
  EXPECT_EQ(LabelOf(-1.5), Label::kNS);
  EXPECT_EQ(LabelOf(-1.51), Label::kNM);
  EXPECT_EQ(LabelOf(2.49), Label::kPM);
  EXPECT_EQ(LabelOf(2.51), Label::kPB);
  EXPECT_EQ(LabelOf(3.0), Label::kPB);
  EXPECT_EQ(LabelOf(-3.0), Label::kNB);
}

TEST(FuzzyInference, ForceBelowSetPointPressesDeeper) {
  const FuzzyInference fuzzy(PaperRuleTable());
  // e < 0 (force below F0) and no change: output > 0 (deeper) once beyond the ZO dead zone.
  for (double e : {-1.6, -2.0, -3.0, -5.0}) EXPECT_GT(fuzzy.Evaluate(e, 0).value, 0) << e;
  for (double e : {1.6, 2.0, 3.0, 5.0}) EXPECT_LT(fuzzy.Evaluate(e, 0).value, 0) << e;
  EXPECT_DOUBLE_EQ(fuzzy.Evaluate(0, 0).value, 0);
}

TEST(FuzzyInference, BadRuleTablesAreNamed) {
  auto parse = [](const std::string& yaml) {
    Config c = Config::FromString(yaml, {}, "bad.yaml");
    return ParseRuleTable(c.List("rules"));
  };
  auto message = [&](const std::string& yaml) {
    try {
      parse(yaml);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("rules: []\n").find("empty"), std::string::npos);
  EXPECT_NE(message("rules: [\"PB PB PM PM PS PS ZO\"]\n").find("has 1 rows, need 7"),
            std::string::npos);
  std::string six = "rules:\n";
  for (int i = 0; i < 7; ++i)
    six += i == 3 ? "  - \"PM PM PS ZO NS NM\"\n" : "  - \"ZO ZO ZO ZO ZO ZO ZO\"\n";
  const std::string m6 = message(six);
  EXPECT_NE(m6.find("rules.3 (e = ZO)"), std::string::npos) << m6;
  EXPECT_NE(m6.find("has 6 labels"), std::string::npos) << m6;
  std::string typo = "rules:\n";
  for (int i = 0; i < 7; ++i)
    typo += i == 5 ? "  - \"ZO ZO ZO XX ZO ZO ZO\"\n" : "  - \"ZO ZO ZO ZO ZO ZO ZO\"\n";
  const std::string mt = message(typo);
  EXPECT_NE(mt.find("unknown fuzzy label 'XX'"), std::string::npos) << mt;
  EXPECT_NE(mt.find("bad.yaml"), std::string::npos) << mt;
}

}  // namespace
}  // namespace seedbed::experiments
