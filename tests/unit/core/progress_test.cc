#include "seedbed/core/progress.h"

#include <gtest/gtest.h>

#include <string>

#include "seedbed/core/log.h"

namespace seedbed {
namespace {

// The final line of a bar, as written to stderr (not a terminal under ctest: one line per draw).
std::string FinalLine(double total, double done) {
  const log::Level level = log::GetLevel();
  log::SetLevel(log::Level::kInfo);
  ::testing::internal::CaptureStderr();
  {
    Progress progress("pass", total, "steps", /*log_interval_s=*/1e9);
    for (int k = 1; k <= done; ++k) progress.Update(k);
    progress.Finish("x");
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  log::SetLevel(level);
  const std::size_t start = err.rfind("pass [");
  return start == std::string::npos ? err : err.substr(start);
}

// A finished run reports what it did; a stopped one (SIGINT, a settling that met its criterion
// early) says how far it got instead of claiming the whole.
TEST(Progress, FinishReportsTheUnitsDone) {
  const std::string complete = FinalLine(100, 100);
  EXPECT_NE(complete.find("[########################] 100 steps in"), std::string::npos)
      << complete;
  const std::string stopped = FinalLine(100, 40);
  EXPECT_NE(stopped.find("[#########...............] 40 of 100 steps in"), std::string::npos)
      << stopped;
  EXPECT_NE(stopped.find(" x"), std::string::npos) << stopped;
}

}  // namespace
}  // namespace seedbed
