// ClumpShares: how the clumps are shared among the threads of the force pass and the dynamics
// stage, even at first and then following the threads' measured speed.
#include <gtest/gtest.h>

#include "seedbed/contact/force_pass.h"

namespace seedbed::contact {
namespace {

std::vector<std::int32_t> Bounds(const ClumpShares& s, int threads, std::int32_t n) {
  std::vector<std::int32_t> b;
  for (int t = 0; t <= threads; ++t) b.push_back(s.Begin(t, threads, n));
  return b;
}

TEST(ClumpShares, EvenUntilTheThreadsHaveBeenTimed) {
  ClumpShares s;
  EXPECT_EQ(Bounds(s, 2, 1000), (std::vector<std::int32_t>{0, 500, 1000}));
  EXPECT_EQ(Bounds(s, 3, 10), (std::vector<std::int32_t>{0, 3, 6, 10}));
  s.Rebalance(2, 1000);  // nothing timed yet
  EXPECT_EQ(Bounds(s, 2, 1000), (std::vector<std::int32_t>{0, 500, 1000}));
  s.AddBusy(0, 1.0);  // thread 1 did no work: no measure of its speed
  s.Rebalance(2, 1000);
  EXPECT_EQ(Bounds(s, 2, 1000), (std::vector<std::int32_t>{0, 500, 1000}));
}

TEST(ClumpShares, MoveHalfWayToEqualTimes) {
  ClumpShares s;
  s.Rebalance(2, 1200);
  // Thread 1 took twice as long for the same number of clumps: equal times would give thread 0
  // two thirds (800); half of the way from 600 is 700.
  s.AddBusy(0, 0.5);
  s.AddBusy(1, 0.25);
  s.AddBusy(1, 0.75);
  s.Rebalance(2, 1200);
  EXPECT_EQ(Bounds(s, 2, 1200), (std::vector<std::int32_t>{0, 700, 1200}));
  // Times reset at each rebalance: equal rates per clump now move the split half-way back.
  s.AddBusy(0, 0.7);
  s.AddBusy(1, 0.5);
  s.Rebalance(2, 1200);
  EXPECT_EQ(Bounds(s, 2, 1200), (std::vector<std::int32_t>{0, 650, 1200}));
}

TEST(ClumpShares, NoShareFallsBelowAQuarterOfAnEvenOne) {
  ClumpShares s;
  s.Rebalance(2, 1000);
  for (int i = 0; i < 20; ++i) {
    s.AddBusy(0, 1.0);
    s.AddBusy(1, 1e-6);  // thread 1 "infinitely" fast
    s.Rebalance(2, 1000);
  }
  const auto b = Bounds(s, 2, 1000);
  EXPECT_GE(b[1], 125 * 0.99);
  EXPECT_LT(b[1], 200);
}

TEST(ClumpShares, AnotherTeamOrClumpCountStartsFromEvenShares) {
  ClumpShares s;
  s.Rebalance(2, 1000);
  s.AddBusy(0, 1.0);
  s.AddBusy(1, 3.0);
  s.Rebalance(2, 1000);
  ASSERT_NE(Bounds(s, 2, 1000)[1], 500);
  // Read with another team size or clump count: even shares, whatever was measured.
  EXPECT_EQ(Bounds(s, 4, 1000), (std::vector<std::int32_t>{0, 250, 500, 750, 1000}));
  EXPECT_EQ(Bounds(s, 2, 999), (std::vector<std::int32_t>{0, 499, 999}));
  // Rebalanced for another clump count: even again.
  s.AddBusy(0, 1.0);
  s.AddBusy(1, 3.0);
  s.Rebalance(2, 998);
  EXPECT_EQ(Bounds(s, 2, 998), (std::vector<std::int32_t>{0, 499, 998}));
  // One thread: everything.
  s.Rebalance(1, 998);
  EXPECT_EQ(Bounds(s, 1, 998), (std::vector<std::int32_t>{0, 998}));
}

}  // namespace
}  // namespace seedbed::contact
