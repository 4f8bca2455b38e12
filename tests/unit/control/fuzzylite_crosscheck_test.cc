// The controller's exports, run by an independent engine: fuzzylite (Debian libfuzzylite-dev,
// linked into the tests only, tests/fuzzylite.cmake) loads the .fll and the .fis and must infer
// the same output as FuzzyInference over a grid that covers every rule cell, the points between
// cells and points far beyond the universes.
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <memory>

#include "experiments/control/fis_export.h"
#include "experiments/control/fuzzy_inference.h"

namespace seedbed::experiments {
namespace {

std::vector<double> Grid() {
  std::vector<double> g;
  for (double x = -5; x <= 5 + 1e-9; x += 0.125) g.push_back(x);
  for (double x : {-1e6, -40.0, -3.01, 3.01, 40.0, 1e6, 0.3333, -2.71}) g.push_back(x);
  return g;
}

void CrossCheck(fl::Engine& engine, const FuzzyInference& mine, const std::string& what) {
  std::string status;
  ASSERT_TRUE(engine.isReady(&status)) << what << ": " << status;
  fl::InputVariable* e = engine.getInputVariable("e");
  fl::InputVariable* ec = engine.getInputVariable("ec");
  fl::OutputVariable* h = engine.getOutputVariable("h");
  int checked = 0;
  for (double x : Grid()) {
    for (double y : Grid()) {
      e->setValue(x);
      ec->setValue(y);
      engine.process();
      const auto r = mine.Evaluate(x, y);
      ASSERT_NEAR(h->getValue(), r.value, 1e-9) << what << " at e = " << x << ", ec = " << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 6000);
}

TEST(FuzzyliteCrossCheck, FllExportInfersTheSame) {
  FuzzyOptions options;
  const std::string fll = ExportFll(options);
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(fll));
  ASSERT_EQ(engine->numberOfRuleBlocks(), 1u);
  EXPECT_EQ(engine->getRuleBlock(0)->numberOfRules(), 49u);
  CrossCheck(*engine, FuzzyInference(options.rules), ".fll");
}

TEST(FuzzyliteCrossCheck, FisExportInfersTheSame) {
  FuzzyOptions options;
  std::unique_ptr<fl::Engine> engine(fl::FisImporter().fromString(ExportFis(options)));
  CrossCheck(*engine, FuzzyInference(options.rules), ".fis");
}

TEST(FuzzyliteCrossCheck, AnotherRuleTableToo) {
  // A table different from the paper's, so that the check does not hinge on one table.
  FuzzyOptions options;
  for (int i = 0; i < kNumLabels; ++i) {
    for (int j = 0; j < kNumLabels; ++j) {
      options.rules[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          LabelAt((i * 3 + j * 5) % kNumLabels);
    }
  }
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(ExportFll(options)));
  CrossCheck(*engine, FuzzyInference(options.rules), ".fll (permuted table)");
}

}  // namespace
}  // namespace seedbed::experiments
